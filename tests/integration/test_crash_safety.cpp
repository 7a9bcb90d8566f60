// kill -9 while imports stream in: after a restart every import that was answered
// 201 is present and intact, and no import is there in part.
#include <atomic>
#include <csignal>
#include <set>
#include <thread>

#include "analysis/coefficient_table.hpp"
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
  const auto datasets = json_of(eng.get("/api/v1/datasets?aircraft=" + id)).at("datasets").as_array();
  std::set<std::string> present;
  for (const auto& d : datasets) {
    const std::string label(d.at("label").as_string());
    present.insert(label);
    // All or nothing: any dataset that is there is whole, acknowledged or not.
    ASSERT_EQ(d.at("points").as_int64(), 4347) << label;
  }
  for (const auto& label : acknowledged) EXPECT_TRUE(present.contains(label)) << "lost acknowledged import " << label;
  // And intact, value for value: check the first and last acknowledged ones.
  for (const auto& d : datasets) {
    const std::string label(d.at("label").as_string());
    if (label != *acknowledged.begin() && label != *acknowledged.rbegin()) continue;
    const auto csv = eng.get("/api/v1/datasets/" + std::to_string(d.at("id").as_int64()) + "/points?format=csv");
    const auto got = analysis::parse_coefficient_table(csv.body);
    ASSERT_EQ(got.rows.size(), expected.rows.size());
    for (std::size_t i = 0; i < got.rows.size(); ++i) {
      ASSERT_EQ(got.rows[i].point.coefficients.as_array(), expected.rows[i].point.coefficients.as_array());
    }
  }
  EXPECT_EQ(test::points_stored(eng), static_cast<std::int64_t>(datasets.size()) * 4347);
}
