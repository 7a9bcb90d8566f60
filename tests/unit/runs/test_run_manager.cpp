// The run manager on an in-memory store: the in-process rig through the same ingest
// and reduction path, run states, abort and resume, crash recovery, admission of
// rig streams, and reduction again with a new calibration.
#include <gtest/gtest.h>
#include <spdlog/sinks/null_sink.h>
#include <spdlog/spdlog.h>

#include <boost/json/parse.hpp>
#include <boost/json/serialize.hpp>

#include <chrono>
#include <thread>

#include "acquisition/run_spec.hpp"
#include "server/events/event_hub.hpp"
#include "server/runs/run_manager.hpp"
#include "server/store/aircraft_repository.hpp"
#include "server/store/dataset_repository.hpp"
#include "server/store/run_repository.hpp"
#include "server/store/store.hpp"
#include "server/store/token_repository.hpp"

using namespace rotary;
using namespace std::chrono_literals;

namespace {

const analysis::ReferenceGeometry gtm_reference{2.08751424, 0.5482951614720001, 0.27898344, 0.25};

class RunManagerTest : public ::testing::Test {
 protected:
  RunManagerTest()
      : store_({":memory:"}),
        log_(std::make_shared<spdlog::logger>("test", std::make_shared<spdlog::sinks::null_sink_mt>())),
        manager_(store_, hub_, log_) {
    aircraft_ = store_.write([](store::Connection& c) { return store::insert_aircraft(c, "GTM", gtm_reference); });
    config_ = add_configuration("BWHV");
  }
  ~RunManagerTest() override { manager_.stop(); }

  store::Id add_configuration(const std::string& name) {
    return store_.write([&](store::Connection& c) {
      return store::insert_configuration(c, aircraft_, name, {"B", "W", "H", "V"});
    });
  }

  static acquisition::RunSpec spec(store::Id config, acquisition::PointKind kind = acquisition::PointKind::wind_on) {
    acquisition::RunSpec s;
    s.configuration_id = config;
    s.kind = kind;
    s.alpha_deg = {10, 40};
    s.beta_deg = {0, 5};
    s.omega_b_2v = {0.0, 0.2};
    s.revolutions = 6;
    s.sample_rate_hz = 500;
    s.fast = true;
    s.seed = 5;
    return s;
  }

  store::Id queue(const acquisition::RunSpec& s) {
    const auto id = store_.write([&](store::Connection& c) { return runs::insert_queued_run(c, s, std::nullopt); });
    manager_.queued(s.rig);
    return id;
  }

  store::RunRecord run(store::Id id) {
    return store_.read([&](store::Connection& c) { return *store::find_run(c, id); });
  }

  store::RunRecord wait_for(store::Id id, const std::set<std::string>& states, std::chrono::seconds timeout = 60s) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      auto r = run(id);
      if (states.contains(std::string(store::name(r.state)))) return r;
      if (std::chrono::steady_clock::now() > deadline) {
        ADD_FAILURE() << "run " << id << " is still " << store::name(r.state);
        return r;
      }
      std::this_thread::sleep_for(5ms);
    }
  }

  std::vector<store::StoredPoint> points_of(const store::RunRecord& r) {
    return store_.read([&](store::Connection& c) { return store::list_points(c, *r.dataset_id); });
  }

  store::Store store_;
  events::EventHub hub_;
  std::shared_ptr<spdlog::logger> log_;
  runs::RunManager manager_;
  store::Id aircraft_ = 0;
  store::Id config_ = 0;
};

}  // namespace

TEST_F(RunManagerTest, ARunGoesQueuedRunningCompletedAndAnnouncesEveryPoint) {
  auto sub = hub_.subscribe(10'000);
  queue(spec(config_, acquisition::PointKind::tare));
  const auto id = queue(spec(config_));
  const auto r = wait_for(id, {"completed", "failed"});
  ASSERT_EQ(store::name(r.state), "completed") << r.message;
  EXPECT_EQ(r.points_done, 10);  // the zero, 8 set-points, the closing zero
  ASSERT_TRUE(r.started_at && r.finished_at);
  const auto pts = points_of(r);
  ASSERT_EQ(pts.size(), 8u);
  for (const auto& p : pts) {
    EXPECT_EQ(p.flags & (acquisition::flag_no_tare | acquisition::flag_saturated), 0u) << p.source;
    // Reduced again at the closing zero, against the zero interpolated in time.
    EXPECT_EQ(p.flags & acquisition::flag_no_closing_zero, 0u) << p.source;
    ASSERT_TRUE(p.point.uncertainty.has_value());
  }
  // The wind-on run's points, in order, each announced with its coefficients.
  std::vector<events::Event> got;
  sub->take(got);
  std::vector<std::string> states;
  std::int64_t last_seq = -1;
  int wind_on_points = 0;
  int reduced = 0;
  for (const auto& e : got) {
    const auto v = boost::json::parse(e.data);
    if (e.type == "reduced" && v.at("run_id").as_int64() == id) ++reduced;
    if (e.type == "run" && v.at("id").as_int64() == id) states.emplace_back(v.at("state").as_string());
    if (e.type == "point" && v.at("run_id").as_int64() == id) {
      EXPECT_EQ(v.at("seq").as_int64(), last_seq + 1);
      last_seq = v.at("seq").as_int64();
      if (v.at("kind") == "wind_on") {
        ++wind_on_points;
        EXPECT_TRUE(v.as_object().contains("Cm"));
      }
    }
  }
  EXPECT_EQ(states, (std::vector<std::string>{"running", "completed"}));
  EXPECT_EQ(wind_on_points, 8);
  EXPECT_EQ(reduced, 1) << "the re-reduction at the closing zero is announced";
}

TEST_F(RunManagerTest, WithoutATareRunEveryWindOnPointIsFlagged) {
  const auto r = wait_for(queue(spec(config_)), {"completed", "failed"});
  ASSERT_EQ(store::name(r.state), "completed") << r.message;
  for (const auto& p : points_of(r)) EXPECT_NE(p.flags & acquisition::flag_no_tare, 0u) << p.source;
}

// Abort part way, resume: the dataset is the one an uninterrupted run with the same
// seed gives, to the last bit (each point is a function of the seed and its index).
TEST_F(RunManagerTest, AbortAndResumeGiveTheDatasetOfAnUninterruptedRun) {
  auto s = spec(config_);
  s.alpha_deg = {0, 10, 20, 30, 40, 50, 60, 70};
  s.revolutions = 20;
  s.sample_rate_hz = 1000;
  auto sub = hub_.subscribe(10'000);
  const auto id = queue(s);
  // Abort once a few points are stored.
  for (int seen = 0; seen < 3;) {
    std::vector<events::Event> got;
    sub->take(got);
    for (const auto& e : got) seen += e.type == "point" ? 1 : 0;
    std::this_thread::sleep_for(1ms);
  }
  const auto aborted = manager_.abort(id, {});
  ASSERT_EQ(store::name(aborted.state), "aborted");
  ASSERT_GT(aborted.points_done, 2);
  ASSERT_LT(aborted.points_done, aborted.points_total) << "the run finished before the abort: make it longer";
  EXPECT_EQ(points_of(aborted).size(), static_cast<std::size_t>(aborted.points_done - 1));
  EXPECT_THROW(manager_.abort(id, {}), runs::RunStateError);
  EXPECT_EQ(store::name(manager_.resume(id, {}).state), "queued");
  const auto resumed = wait_for(id, {"completed", "failed"});
  ASSERT_EQ(store::name(resumed.state), "completed") << resumed.message;
  EXPECT_THROW(manager_.resume(id, {}), runs::RunStateError);

  auto fresh = s;
  fresh.configuration_id = add_configuration("BWHV-again");
  const auto reference = wait_for(queue(fresh), {"completed", "failed"});
  const auto a = points_of(resumed);
  const auto b = points_of(reference);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].point.alpha_deg, b[i].point.alpha_deg);
    EXPECT_EQ(a[i].point.coefficients.as_array(), b[i].point.coefficients.as_array()) << "point " << i;
    EXPECT_EQ(*a[i].point.uncertainty, *b[i].point.uncertainty) << "point " << i;
  }
}

TEST_F(RunManagerTest, RunsOfOneRigQueueAndOtherRigsRunAtTheSameTime) {
  auto s1 = spec(config_);
  auto s2 = spec(config_);
  s2.seed = 6;
  auto s3 = spec(add_configuration("other"));
  s3.rig = "sim-2";
  const auto a = queue(s1);
  const auto b = queue(s2);
  const auto c = queue(s3);
  for (auto id : {a, b, c}) EXPECT_EQ(store::name(wait_for(id, {"completed", "failed"}).state), "completed");
  // One rig, one run at a time: b started after a finished.
  EXPECT_GE(*run(b).started_at, *run(a).finished_at);
}

TEST_F(RunManagerTest, ARunLeftRunningByACrashIsInterruptedAtStart) {
  const auto id = store_.write([&](store::Connection& c) {
    auto s = spec(config_);
    s.rig = "sim-9";
    const auto run_id = runs::insert_queued_run(c, s, std::nullopt);
    store::set_run_state(c, run_id, store::RunState::running, "", true, false);
    return run_id;
  });
  manager_.start();
  const auto r = run(id);
  EXPECT_EQ(store::name(r.state), "interrupted");
  EXPECT_TRUE(r.finished_at.has_value());
}

TEST_F(RunManagerTest, AnExternalRigMayStreamOnlyItsRunsPointsInOrder) {
  auto s = spec(config_);
  s.external = true;
  s.rig = "ext-1";
  const auto id = queue(s);
  wait_for(id, {"running"});
  using K = runs::PointSink::Admission::Kind;
  acquisition::PointBegin b;
  b.run_id = static_cast<std::uint64_t>(id);
  b.point = 0;
  b.kind = acquisition::PointKind::zero;
  EXPECT_EQ(manager_.admit("ext-2", b).kind, K::refuse) << "another rig";
  EXPECT_EQ(manager_.admit("ext-1@in-process", b).kind, K::refuse);
  EXPECT_EQ(manager_.admit("ext-1", b).kind, K::accept);
  auto later = b;
  later.point = 3;
  later.kind = acquisition::PointKind::wind_on;
  later.alpha_deg = 10;  // the third point of the matrix: α 10, β 5, Ω̄ 0
  later.beta_deg = 5;
  EXPECT_EQ(manager_.admit("ext-1", later).code, acquisition::ErrorCode::out_of_order);
  auto wrong = b;
  wrong.alpha_deg = 5;
  EXPECT_EQ(manager_.admit("ext-1", wrong).code, acquisition::ErrorCode::unknown_point) << "not the run's set-point";
  auto past = b;
  past.point = 99;
  EXPECT_EQ(manager_.admit("ext-1", past).code, acquisition::ErrorCode::unknown_point);
  auto unknown = b;
  unknown.run_id = 999;
  EXPECT_EQ(manager_.admit("ext-1", unknown).code, acquisition::ErrorCode::unknown_run);
  EXPECT_THROW(manager_.reduce_again(id, {}), runs::RunStateError) << "not while it runs";
  EXPECT_EQ(store::name(manager_.abort(id, {}).state), "aborted");
}

// A new calibration changes the coefficients in proportion; the old one brings back
// exactly what the first reduction gave.
TEST_F(RunManagerTest, ReductionAgainUsesTheCurrentCalibration) {
  queue(spec(config_, acquisition::PointKind::tare));
  const auto id = queue(spec(config_));
  const auto r = wait_for(id, {"completed", "failed"});
  ASSERT_EQ(store::name(r.state), "completed");
  const auto before = points_of(r);
  const auto rig = store_.read([](store::Connection& c) { return *store::find_rig(c, "sim-1"); });
  auto cal = acquisition::calibration_from_json(boost::json::parse(rig.calibration_json));
  const auto original = cal;
  cal.interactions *= 1.02;  // a balance 2 % more sensitive than first thought
  const auto put = [&](const acquisition::BalanceCalibration& c) {
    store_.write([&](store::Connection& conn) {
      store::update_rig(conn, "sim-1", boost::json::serialize(acquisition::to_json(c)), rig.saturation_mv_v);
    });
  };
  put(cal);
  const auto summary = manager_.reduce_again(id, {});
  EXPECT_EQ(summary.reduced, 10);
  EXPECT_EQ(summary.without_raw, 0);
  const auto after = points_of(r);
  ASSERT_EQ(after.size(), before.size());
  for (std::size_t i = 0; i < after.size(); ++i) {
    // The tares were reduced with the old calibration, so the comparison is of the
    // normal force, which the weight tare barely affects at these loads: within 1 %
    // of the 1/1.02 scaling (the second-order terms break exact proportionality).
    const double ratio = after[i].point.coefficients.cz / before[i].point.coefficients.cz;
    EXPECT_NEAR(ratio, 1.0 / 1.02, 0.01) << i;
  }
  put(original);
  manager_.reduce_again(id, {});
  const auto again = points_of(r);
  for (std::size_t i = 0; i < again.size(); ++i) {
    EXPECT_EQ(again[i].point.coefficients.as_array(), before[i].point.coefficients.as_array()) << i;
  }
}

// Retention: the raw blocks of runs finished before the cutoff go; their reduced
// points stay, and reducing the run again keeps them as they were.
TEST_F(RunManagerTest, RawBlocksPastTheRetentionAreDroppedAndThePointsKept) {
  const auto id = queue(spec(config_));
  const auto r = wait_for(id, {"completed", "failed"});
  ASSERT_EQ(store::name(r.state), "completed");
  const auto before = points_of(r);
  const auto first_point = store_.read([&](store::Connection& c) { return *store::find_run_point(c, id, 1); });
  const auto has_raw = [&] {
    return store_.read([&](store::Connection& c) {
      return store::for_each_raw_block(c, first_point.id, [](const store::RawBlockView&) {});
    });
  };
  ASSERT_TRUE(has_raw());
  // A cutoff before the run finished keeps everything.
  EXPECT_EQ(store_.write([](store::Connection& c) { return store::prune_raw_blocks(c, "2000-01-01T00:00:00.000Z"); }),
            0);
  EXPECT_TRUE(has_raw());
  const auto dropped =
      store_.write([](store::Connection& c) { return store::prune_raw_blocks(c, "2999-01-01T00:00:00.000Z"); });
  EXPECT_GT(dropped, 0);
  EXPECT_FALSE(has_raw());
  const auto summary = manager_.reduce_again(id, {});
  EXPECT_EQ(summary.reduced, 0);
  EXPECT_EQ(summary.without_raw, 10);
  const auto after = points_of(r);
  ASSERT_EQ(after.size(), before.size());
  for (std::size_t i = 0; i < after.size(); ++i) {
    EXPECT_EQ(after[i].point.coefficients.as_array(), before[i].point.coefficients.as_array());
  }
}
