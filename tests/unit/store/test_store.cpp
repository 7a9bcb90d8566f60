#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "server/store/aircraft_repository.hpp"
#include "server/store/dataset_repository.hpp"
#include "server/store/store.hpp"
#include "server/store/token_repository.hpp"

using namespace rotary::store;
using rotary::analysis::ControlSetting;
using rotary::analysis::MassCase;
using rotary::analysis::TestPoint;

namespace {

const rotary::analysis::ReferenceGeometry gtm_ref{2.08751424, 0.54829516, 0.27898344, 0.25};

TestPoint point(double alpha, double omega) {
  TestPoint p;
  p.alpha_deg = alpha;
  p.omega_b_2v = omega;
  p.coefficients = {0.01 * alpha, 0.0, -0.05 * alpha, 0.001, -0.01, omega};
  return p;
}

class TempDir {
 public:
  TempDir() {
    path_ = std::filesystem::temp_directory_path() /
            ("rotary-store-" + std::to_string(::getpid()) + "-" + std::to_string(counter_++));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  static inline int counter_ = 0;
  std::filesystem::path path_;
};

}  // namespace

TEST(Store, WritesAreVisibleToReadersAfterCommit) {
  Store store({":memory:"});
  const Id id = store.write([](Connection& c) { return insert_aircraft(c, "GTM", gtm_ref); });
  const auto found = store.read([&](Connection& c) { return find_aircraft(c, id); });
  ASSERT_TRUE(found.has_value());
  EXPECT_EQ(found->name, "GTM");
  EXPECT_EQ(found->reference.span_m, gtm_ref.span_m);
}

TEST(Store, AFailingJobLeavesNothingAndRethrows) {
  Store store({":memory:"});
  EXPECT_THROW(store.write([](Connection& c) {
    insert_aircraft(c, "half", gtm_ref);
    throw std::runtime_error("changed my mind");
  }),
               std::runtime_error);
  EXPECT_TRUE(store.read([](Connection& c) { return list_aircraft(c); }).empty());
}

// Concurrent writers are batched into shared commits; one job's failure must undo
// only that job.
TEST(Store, BatchedJobsFailIndependently) {
  TempDir dir;
  Store store({(dir.path() / "t.db").string()});
  constexpr int writers = 8;
  constexpr int jobs = 50;
  std::atomic<int> failures{0};
  std::vector<std::thread> threads;
  for (int w = 0; w < writers; ++w) {
    threads.emplace_back([&, w] {
      for (int j = 0; j < jobs; ++j) {
        try {
          store.write([&](Connection& c) {
            insert_aircraft(c, "a" + std::to_string(w) + "-" + std::to_string(j), gtm_ref);
            if (j % 5 == 0) throw std::runtime_error("fail");
          });
        } catch (const std::runtime_error&) {
          ++failures;
        }
      }
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(failures.load(), writers * jobs / 5);
  const auto all = store.read([](Connection& c) { return list_aircraft(c); });
  EXPECT_EQ(all.size(), static_cast<std::size_t>(writers * jobs * 4 / 5));
  for (const auto& a : all) {
    const int j = std::stoi(a.name.substr(a.name.find('-') + 1));
    EXPECT_NE(j % 5, 0) << a.name;
  }
}

TEST(Store, ReopeningKeepsDataAndVersion) {
  TempDir dir;
  const auto path = (dir.path() / "t.db").string();
  {
    Store store({path});
    store.write([](Connection& c) { insert_aircraft(c, "kept", gtm_ref); });
  }
  Store again({path});
  EXPECT_EQ(again.schema_version(), again.schema_version_at_open());
  EXPECT_EQ(again.read([](Connection& c) { return list_aircraft(c); }).size(), 1u);
}

TEST(Store, WritesAfterStopAreRefused) {
  Store store({":memory:"});
  store.stop();
  EXPECT_THROW(store.write([](Connection& c) { insert_aircraft(c, "late", gtm_ref); }), StoreStopped);
}

TEST(Repositories, MassCasesRoundTripAndCascadeWithTheirAircraft) {
  Store store({":memory:"});
  const MassCase mc{"full", 26.19, 1.65, 6.31, 7.57, 0.37, 0.2199, 1219.2};
  const auto [aid, mid] = store.write([&](Connection& c) {
    const Id a = insert_aircraft(c, "GTM", gtm_ref);
    return std::pair{a, insert_mass_case(c, a, mc)};
  });
  auto got = store.read([&, mid = mid](Connection& c) { return find_mass_case(c, mid); });
  ASSERT_TRUE(got);
  EXPECT_EQ(got->mass_case.izz_kg_m2, 7.57);
  EXPECT_EQ(got->mass_case.name, "full");
  MassCase heavier = mc;
  heavier.mass_kg = 30;
  EXPECT_TRUE(store.write([&, mid = mid](Connection& c) { return update_mass_case(c, mid, heavier); }));
  EXPECT_EQ(store.read([&, mid = mid](Connection& c) { return find_mass_case(c, mid); })->mass_case.mass_kg, 30);
  EXPECT_FALSE(store.write([](Connection& c) { return update_mass_case(c, 999, MassCase{}); }));
  store.write([&, aid = aid](Connection& c) { c.cached("DELETE FROM aircraft WHERE id = ?").bind(1, aid).run(); });
  EXPECT_FALSE(store.read([&, mid = mid](Connection& c) { return find_mass_case(c, mid); }));
}

TEST(Repositories, AMassCaseNeedsAnExistingAircraft) {
  Store store({":memory:"});
  try {
    store.write([](Connection& c) { insert_mass_case(c, 42, MassCase{"x", 1, 1, 1, 1, 0, 0, 0}); });
    FAIL();
  } catch (const SqliteError& e) {
    EXPECT_TRUE(e.is_constraint());
  }
}

TEST(Repositories, ConfigurationNamesAreUniquePerAircraft) {
  Store store({":memory:"});
  const Id a = store.write([](Connection& c) { return insert_aircraft(c, "GTM", gtm_ref); });
  const Id cfg = store.write([&](Connection& c) { return insert_configuration(c, a, "BWHV", {"B", "W", "H", "V"}); });
  EXPECT_THROW(store.write([&](Connection& c) { return insert_configuration(c, a, "BWHV", {}); }), SqliteError);
  const auto found = store.read([&](Connection& c) { return find_configuration_by_name(c, a, "BWHV"); });
  ASSERT_TRUE(found);
  EXPECT_EQ(found->id, cfg);
  EXPECT_EQ(found->components, (std::vector<std::string>{"B", "W", "H", "V"}));
}

TEST(Repositories, PointsKeepOrderUncertaintyAndCounts) {
  Store store({":memory:"});
  std::vector<TestPoint> pts{point(10, 0.1), point(20, -0.2), point(30, 0.3)};
  pts[1].uncertainty = std::array<double, 6>{1e-3, 2e-3, 3e-3, 4e-4, 5e-4, 6e-4};
  const Id ds = store.write([&](Connection& c) {
    const Id a = insert_aircraft(c, "GTM", gtm_ref);
    const Id cfg = insert_configuration(c, a, "complete", {});
    const Id d = find_or_create_dataset(c, cfg, ControlSetting{-20, 0, -30}, "import");
    EXPECT_EQ(find_or_create_dataset(c, cfg, ControlSetting{-20, 0, -30}, "run"), d);
    std::vector<NewPoint> np;
    for (const auto& p : pts) np.push_back({&p, "test", std::nullopt, std::nullopt, 0});
    insert_points(c, d, np);
    insert_points(c, d, std::span<const NewPoint>(np).first(1));  // appended after the others
    return d;
  });
  const auto stored = store.read([&](Connection& c) { return list_points(c, ds); });
  ASSERT_EQ(stored.size(), 4u);
  EXPECT_EQ(stored[0].seq, 1);
  EXPECT_EQ(stored[3].seq, 4);
  EXPECT_EQ(stored[1].point.alpha_deg, 20);
  EXPECT_EQ(stored[1].point.coefficients.cn, -0.2);
  ASSERT_TRUE(stored[1].point.uncertainty);
  EXPECT_EQ((*stored[1].point.uncertainty)[5], 6e-4);
  EXPECT_FALSE(stored[0].point.uncertainty);
  const auto d = store.read([&](Connection& c) { return find_dataset(c, ds); });
  ASSERT_TRUE(d);
  EXPECT_EQ(d->point_count, 4);
  EXPECT_EQ(d->controls, (ControlSetting{-20, 0, -30}));
  EXPECT_EQ(d->configuration_name, "complete");
  EXPECT_TRUE(store.read([&](Connection& c) { return dataset_has_uncertainty(c, ds); }));
  EXPECT_EQ(store.read([](Connection& c) { return count_points(c); }), 4);
}

TEST(Repositories, TokensAreListedRevokedAndAudited) {
  Store store({":memory:"});
  const Id t = store.write([](Connection& c) { return insert_token(c, "ops", Role::operator_, std::string(64, 'a')); });
  EXPECT_EQ(store.read([](Connection& c) { return list_active_tokens(c); }).size(), 1u);
  EXPECT_TRUE(store.write([&](Connection& c) { return revoke_token(c, t); }));
  EXPECT_FALSE(store.write([&](Connection& c) { return revoke_token(c, t); }));
  EXPECT_TRUE(store.read([](Connection& c) { return list_active_tokens(c); }).empty());
  store.write([&](Connection& c) {
    AuditEntry e;
    e.token_id = t;
    e.role = Role::operator_;
    e.action = "aircraft.create";
    e.target = "aircraft/1";
    append_audit(c, e);
  });
  const auto log = store.read([](Connection& c) { return list_audit(c, 10); });
  ASSERT_EQ(log.size(), 1u);
  EXPECT_EQ(log[0].entry.action, "aircraft.create");
  EXPECT_EQ(log[0].entry.role, Role::operator_);
}

// Readers keep their snapshot between uses while nothing is committed; every
// committed write must still be visible to the next read, from any thread.
TEST(Store, EveryCommittedWriteIsVisibleToTheNextRead) {
  TempDir dir;
  Store store({(dir.path() / "t.db").string()});
  std::atomic<bool> stop{false};
  // Background readers keep snapshots alive in the pool while the writes go on.
  std::vector<std::thread> readers;
  for (int r = 0; r < 3; ++r) {
    readers.emplace_back([&] {
      while (!stop) store.read([](Connection& c) { return list_aircraft(c).size(); });
    });
  }
  for (int i = 0; i < 300; ++i) {
    store.write([&](Connection& c) { insert_aircraft(c, "a" + std::to_string(i), gtm_ref); });
    const auto n = store.read([](Connection& c) { return list_aircraft(c).size(); });
    ASSERT_EQ(n, static_cast<std::size_t>(i + 1)) << "a read after write " << i << " missed it";
  }
  stop = true;
  for (auto& t : readers) t.join();
}

// Kept snapshots must not stop checkpoints: under steady reads and writes the WAL
// stays near its auto-checkpoint size (1000 pages of 4 KiB) instead of growing.
TEST(Store, KeptSnapshotsDoNotStarveCheckpoints) {
  TempDir dir;
  const auto db = dir.path() / "t.db";
  Store store({db.string()});
  std::atomic<bool> stop{false};
  std::thread reader([&] {
    while (!stop) store.read([](Connection& c) { return count_points(c); });
  });
  const std::string blob(2000, 'x');
  for (int i = 0; i < 6000; ++i) {
    store.write([&](Connection& c) { insert_aircraft(c, blob.substr(0, 150) + std::to_string(i), gtm_ref); });
  }
  stop = true;
  reader.join();
  const auto wal = std::filesystem::file_size(db.string() + "-wal");
  EXPECT_LT(wal, std::uintmax_t{16} << 20) << "the WAL grew to " << wal << " bytes";
}

// Whatever SQLite does when the disk fills (here: a page limit), what a job was told
// must be what is stored: success means present, failure means absent.
TEST(Store, ReportedOutcomeMatchesWhatIsStoredWhenTheDatabaseFills) {
  TempDir dir;
  Store store({(dir.path() / "t.db").string()});
  const auto pages = store.read([](Connection& c) {
    auto& st = c.cached("PRAGMA page_count");
    return st.step() ? st.get_int64(0) : 0;
  });
  store.write([&](Connection& c) { c.exec("PRAGMA max_page_count = " + std::to_string(pages + 8)); });
  constexpr int writers = 4;
  constexpr int jobs = 60;
  std::mutex m;
  std::map<std::string, bool> told;  // name → success
  std::vector<std::thread> threads;
  for (int w = 0; w < writers; ++w) {
    threads.emplace_back([&, w] {
      for (int j = 0; j < jobs; ++j) {
        const std::string name = "a" + std::to_string(w) + "-" + std::to_string(j) + std::string(900, 'x');
        bool ok = true;
        try {
          store.write([&](Connection& c) { insert_aircraft(c, name.substr(0, 200), gtm_ref); });
        } catch (const SqliteError&) {
          ok = false;
        }
        std::lock_guard lock(m);
        told[name.substr(0, 200)] = ok;
      }
    });
  }
  for (auto& t : threads) t.join();
  std::set<std::string> stored;
  for (const auto& a : store.read([](Connection& c) { return list_aircraft(c); })) stored.insert(a.name);
  int failures = 0;
  for (const auto& [name, ok] : told) {
    EXPECT_EQ(stored.contains(name), ok) << name.substr(0, 8) << (ok ? " reported stored" : " reported failed");
    failures += ok ? 0 : 1;
  }
  EXPECT_GT(failures, 0) << "the page limit should have been reached";
  EXPECT_LT(failures, writers * jobs) << "some jobs fit before the limit";
}
