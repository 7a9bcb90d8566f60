// The committed corpus of bad inputs (tests/data/bad/): each gets its 4xx, nothing is
// stored, and the daemon stays healthy throughout.
#include <algorithm>
#include <filesystem>

#include "tests/integration/daemon_test.hpp"

using namespace rotary;
using test::DaemonTest;

namespace {

struct BadInput {
  std::filesystem::path file;
  std::string kind;
  int status = 0;
};

std::vector<BadInput> corpus() {
  std::vector<BadInput> out;
  for (const auto& e : std::filesystem::directory_iterator(test::source_dir() / "tests" / "data" / "bad")) {
    const std::string name = e.path().filename().string();
    const auto first = name.find('.');
    const auto second = name.find('.', first + 1);
    if (first == std::string::npos || second == std::string::npos || name.starts_with("README")) continue;
    out.push_back({e.path(), name.substr(0, first), std::stoi(name.substr(first + 1, second - first - 1))});
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.file < b.file; });
  return out;
}

void replace_all(std::string& s, const std::string& from, const std::string& to) {
  for (std::size_t p; (p = s.find(from)) != std::string::npos;) s.replace(p, from.size(), to);
}

}  // namespace

TEST_F(DaemonTest, EveryBadInputOfTheCorpusGetsItsStatus) {
  auto ops = client("operator");
  auto eng = client("engineer");
  const auto aircraft = std::to_string(create_gtm(ops));
  const auto inputs = corpus();
  ASSERT_GE(inputs.size(), 40u);
  const auto datasets_before = json_of(ops.get("/api/v1/datasets")).at("datasets").as_array().size();
  const auto aircraft_before = json_of(ops.get("/api/v1/aircraft")).at("aircraft").as_array().size();
  for (const auto& in : inputs) {
    std::string body = test::read_text(in.file);
    const std::string what = in.file.filename().string();
    if (in.kind == "aircraft") {
      expect_problem(ops.post_json("/api/v1/aircraft", body), in.status, what);
    } else if (in.kind == "mass-case") {
      expect_problem(eng.post_json("/api/v1/aircraft/" + aircraft + "/mass-cases", body), in.status, what);
    } else if (in.kind == "import") {
      expect_problem(ops.request("POST", "/api/v1/aircraft/" + aircraft + "/import?config=bad", body, "text/csv"),
                     in.status, what);
    } else if (in.kind == "raw") {
      replace_all(body, "{{OPERATOR_TOKEN}}", daemon_->token("operator"));
      replace_all(body, "{{ENGINEER_TOKEN}}", daemon_->token("engineer"));
      replace_all(body, "{{AIRCRAFT_ID}}", aircraft);
      const std::string answer = test::raw_exchange(daemon_->port(), body);
      EXPECT_EQ(test::status_of(answer), in.status) << what << "\n" << answer.substr(0, 400);
      EXPECT_NE(answer.find("application/problem+json"), std::string::npos) << what;
    } else {
      ADD_FAILURE() << "unknown kind of bad input: " << what;
    }
    expect_healthy();
  }
  EXPECT_EQ(json_of(ops.get("/api/v1/datasets")).at("datasets").as_array().size(), datasets_before);
  EXPECT_EQ(json_of(ops.get("/api/v1/aircraft")).at("aircraft").as_array().size(), aircraft_before);
  EXPECT_EQ(test::points_stored(ops), 0);
}
