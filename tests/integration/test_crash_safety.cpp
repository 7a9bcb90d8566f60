// kill -9 while imports stream in: after a restart every import that was answered
// 201 is present and intact, and no import is there in part.
#include <atomic>
#include <csignal>
#include <map>
#include <set>
#include <thread>

#include "analysis/aircraft/coefficient_table.hpp"
#include "tests/integration/daemon_test.hpp"

using namespace rotary;
using test::DaemonTest;

TEST_F(DaemonTest, KillNineDuringImportsLosesNothingAcknowledged) {
  auto ops = client("operator");
  const auto id = std::to_string(create_gtm(ops));
  const std::string table = test::read_text(test::gtm_dir() / "rb_prospin_right.csv");
  const auto expected = analysis::parse_coefficient_table(table);

  std::set<std::string> acknowledged;
  std::atomic<int> sent{0};
  std::vector<std::thread> importers;
  std::mutex mutex;
  for (int w = 0; w < 2; ++w) {
    importers.emplace_back([&, w] {
      client::HttpClient c(daemon_->url());
      c.set_bearer_token(daemon_->token("operator"));
      for (int i = 0;; ++i) {
        const std::string label = "w" + std::to_string(w) + "-" + std::to_string(i);
        try {
          ++sent;
          const auto r =
              c.request("POST", "/api/v1/aircraft/" + id + "/import?config=complete&label=" + label, table, "text/csv");
          if (r.status != 201) return;
          std::lock_guard lock(mutex);
          acknowledged.insert(label);
        } catch (const client::ConnectionError&) {
          return;  // the daemon is gone
        }
      }
    });
  }
  // Let a number of imports commit, then kill in the middle of the stream.
  while (true) {
    {
      std::lock_guard lock(mutex);
      if (acknowledged.size() >= 6) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  daemon_->kill_hard();
  for (auto& t : importers) t.join();
  ASSERT_GE(acknowledged.size(), 6u);
  ASSERT_GT(sent.load(), static_cast<int>(acknowledged.size())) << "some import must have been cut off";

  daemon_->start();
  auto eng = client("engineer");
  // Every import that got its 201 is there …
  std::map<std::string, std::int64_t> import_of_label;
  const auto aircraft = json_of(eng.get("/api/v1/aircraft/" + id));
  for (const auto& i : aircraft.at("imports").as_array()) {
    import_of_label[std::string(i.at("label").as_string())] = i.at("id").as_int64();
  }
  for (const auto& label : acknowledged)
    EXPECT_TRUE(import_of_label.contains(label)) << "lost acknowledged import " << label;
  // … whole (all or nothing: no import is there in part, acknowledged or not) …
  const auto datasets = json_of(eng.get("/api/v1/datasets?aircraft=" + id)).at("datasets").as_array();
  ASSERT_EQ(datasets.size(), 1u) << "every import joins the one dataset of (complete, its controls)";
  const auto points =
      json_of(eng.get("/api/v1/datasets/" + std::to_string(datasets[0].at("id").as_int64()) + "/points"));
  std::map<std::string, std::vector<const boost::json::object*>> by_import;
  for (const auto& p : points.at("points").as_array()) {
    const std::string source(p.at("source").as_string());
    by_import[source.substr(0, source.find(','))].push_back(&p.as_object());
  }
  EXPECT_EQ(by_import.size(), import_of_label.size());
  for (const auto& [import, rows] : by_import) EXPECT_EQ(rows.size(), 4347u) << import;
  // … and intact, value for value: the first and the last acknowledged ones.
  for (const auto& label : {*acknowledged.begin(), *acknowledged.rbegin()}) {
    const auto& rows = by_import["import " + std::to_string(import_of_label[label])];
    ASSERT_EQ(rows.size(), expected.rows.size());
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const auto& want = expected.rows[i].point.coefficients;
      ASSERT_EQ(rows[i]->at("CX").to_number<double>(), want.cx) << label << " row " << i;
      ASSERT_EQ(rows[i]->at("Cn").to_number<double>(), want.cn) << label << " row " << i;
    }
  }
  EXPECT_EQ(test::points_stored(eng), static_cast<std::int64_t>(import_of_label.size()) * 4347);
}
