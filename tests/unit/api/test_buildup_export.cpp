// The component build-up export through the router: a manufactured campaign whose
// components each add a known amount, so that every increment is known exactly.
#include <cmath>
#include <map>
#include <sstream>

#include "analysis/aircraft/coefficients.hpp"
#include "analysis/text/number_text.hpp"
#include "tests/unit/api/api_fixture.hpp"

using namespace rotary;
using rotary::test::ApiFixture;

namespace {

// What each component adds to coefficient k (0…5: CX CY CZ Cl Cm Cn) at a condition;
// CL and CD follow from CX CY CZ on import.
double part(char component, int k, double alpha, double beta, double omega) {
  const double a = alpha * std::numbers::pi / 180.0;
  switch (component) {
    case 'B':
      return 0.01 * (k + 1) + 0.002 * std::sin(a) + 0.001 * beta;
    case 'W':
      return 0.3 * std::sin(2 * a) * (k + 1) - 0.05 * omega;
    case 'H':
      return -0.02 * (k - 3) * std::cos(a) + 0.01 * omega;
    case 'V':
      return 0.004 * beta * (k + 1) - 0.1 * omega;
    default:
      return 0.0;
  }
}

double value(const std::string& config, int k, double alpha, double beta, double omega) {
  double sum = 0.0;
  for (char c : config) sum += part(c, k, alpha, beta, omega);
  return sum;
}

struct Row {
  std::map<std::string, std::string> f;
  double num(const std::string& name) const { return *analysis::parse_double(f.at(name)); }
};

// The CSV as rows by column name, comment lines apart.
std::vector<Row> parse_csv(const std::string& text, std::vector<std::string>& comments) {
  std::istringstream in(text);
  std::string line;
  std::vector<std::string> header;
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    if (line.starts_with("#")) {
      comments.push_back(line);
      continue;
    }
    std::vector<std::string> fields;
    std::string field;
    std::istringstream ls(line);
    while (std::getline(ls, field, ',')) fields.push_back(field);
    if (line.ends_with(",")) fields.emplace_back();
    if (header.empty()) {
      header = fields;
      continue;
    }
    EXPECT_EQ(fields.size(), header.size()) << line;
    Row r;
    for (std::size_t i = 0; i < header.size() && i < fields.size(); ++i) r.f[header[i]] = fields[i];
    rows.push_back(std::move(r));
  }
  return rows;
}

const char* const names[8] = {"CX", "CY", "CZ", "Cl", "Cm", "Cn", "CL", "CD"};

class BuildupExport : public ApiFixture {
 protected:
  // B, BW, BWH and BWHV at neutral controls on α {0,10,20} × β {0,5} × Ω̄ {0, 0.1};
  // B and BW also at δe −10. BWH misses one condition; B repeats one; BW's α is
  // set 0.004° off nominal; BWH and BWHV carry uncertainties.
  std::int64_t campaign() {
    const auto aircraft = create_gtm();
    std::string csv = "config,alpha_deg,beta_deg,omega_b_2v,de_deg,CX,CY,CZ,Cl,Cm,Cn,u_CX,u_CY,u_CZ,u_Cl,u_Cm,u_Cn\n";
    auto row = [&](const std::string& config, double alpha, double beta, double omega, double de, double offset) {
      std::string line = config + "," + analysis::format_shortest(alpha + (config == "BW" ? 0.004 : 0.0)) + "," +
                         analysis::format_shortest(beta) + "," + analysis::format_shortest(omega) + "," +
                         analysis::format_shortest(de);
      for (int k = 0; k < 6; ++k)
        line += "," + analysis::format_shortest(value(config, k, alpha, beta, omega) + offset);
      const bool with_u = config.size() >= 3;
      for (int k = 0; k < 6; ++k) line += with_u ? (config == "BWH" ? ",0.003" : ",0.004") : ",";
      csv += line + "\n";
    };
    for (const std::string config : {"B", "BW", "BWH", "BWHV"}) {
      for (double alpha : {0.0, 10.0, 20.0}) {
        for (double beta : {0.0, 5.0}) {
          for (double omega : {0.0, 0.1}) {
            if (config == "BWH" && alpha == 20.0 && beta == 5.0 && omega == 0.1) continue;
            row(config, alpha, beta, omega, 0.0, 0.0);
            if (config.size() <= 2) row(config, alpha, beta, omega, -10.0, 0.0);
          }
        }
      }
    }
    // A repeat of B at α 0, β 0, Ω̄ 0, neutral: +0.002 and −0.002 about the first.
    row("B", 0.0, 0.0, 0.0, 0.0, 0.002);
    row("B", 0.0, 0.0, 0.0, 0.0, -0.002);
    // (The uncertainty columns must be all or none per row: B and BW rows leave them empty.)
    const auto r = post_csv("/api/v1/aircraft/" + std::to_string(aircraft) + "/import", csv);
    EXPECT_EQ(r.status, 201) << r.body;
    return aircraft;
  }

  std::string drain(const api::Response& r) {
    EXPECT_EQ(r.status, 200) << r.body;
    return r.body;
  }
};

}  // namespace

TEST_F(BuildupExport, CsvGivesEveryIncrementAtTheCommonConditions) {
  const auto aircraft = campaign();
  const auto resp = get("/api/v1/aircraft/" + std::to_string(aircraft) + "/buildup?format=csv", store::Role::engineer);
  EXPECT_EQ(resp.content_type, "text/csv; charset=utf-8");
  std::vector<std::string> comments;
  const auto rows = parse_csv(drain(resp), comments);
  // Neutral: 12 conditions, one not measured on BWH: 11 × 4 rows. δe −10: 12 × 2 (B, BW).
  ASSERT_EQ(rows.size(), 11u * 4 + 12u * 2);
  ASSERT_FALSE(comments.empty());
  EXPECT_EQ(comments.back(),
            "# 23 conditions exported; 1 left out, not measured on every configuration compared at "
            "their control setting");
  const std::map<std::string, std::string> base_of = {{"B", ""}, {"BW", "B"}, {"BWH", "BW"}, {"BWHV", "BWH"}};
  for (const auto& r : rows) {
    const std::string config = r.f.at("config");
    const double alpha = r.num("alpha_deg"), beta = r.num("beta_deg"), omega = r.num("omega_b_2v");
    EXPECT_TRUE(alpha == 0.0 || alpha == 10.0 || alpha == 20.0) << alpha;  // BW's 10.004 is on the grid
    EXPECT_EQ(r.f.at("base_config"), base_of.at(config));
    const bool repeated = config == "B" && alpha == 0.0 && beta == 0.0 && omega == 0.0 && r.num("de_deg") == 0.0;
    EXPECT_EQ(r.f.at("repeats"), repeated ? "3" : "1");
    for (int k = 0; k < 6; ++k) {
      EXPECT_NEAR(r.num(names[k]), value(config, k, alpha, beta, omega), 1e-12) << config << " " << names[k];
      if (config == "B") {
        EXPECT_EQ(r.f.at(std::string("d") + names[k]), "");
        continue;
      }
      EXPECT_EQ(r.f.at("adds"), std::string(1, config.back()));
      EXPECT_NEAR(r.num(std::string("d") + names[k]), part(config.back(), k, alpha, beta, omega), 1e-12)
          << config << " " << names[k] << " at " << alpha << " " << beta << " " << omega;
    }
    // CL and CD are linear in CX CY CZ at one α and β, so their increments are the
    // lift and drag of the part's forces — up to BW's 0.004° (7e-5 rad) off nominal,
    // times the size of its coefficients (under 3.5): 2.4e-4.
    if (config != "B") {
      const double tol = config == "BWHV" ? 1e-12 : 2.5e-4;
      const auto ld = analysis::lift_drag_from_body(
          alpha * std::numbers::pi / 180.0, beta * std::numbers::pi / 180.0, part(config.back(), 0, alpha, beta, omega),
          part(config.back(), 1, alpha, beta, omega), part(config.back(), 2, alpha, beta, omega));
      EXPECT_NEAR(r.num("dCL"), ld.c_lift, tol) << config;
      EXPECT_NEAR(r.num("dCD"), ld.c_drag, tol) << config;
    }
    // The scatter of B's three repeats (0, ±0.002): s = 0.002, standard error 0.002/√3.
    if (repeated) {
      EXPECT_NEAR(r.num("u_Cm"), 0.002 / std::sqrt(3.0), 1e-12);
    }
    if (config == "BWH") {
      EXPECT_NEAR(r.num("u_Cm"), 0.003, 1e-15);
    }
    // BWHV over BWH: both measured with uncertainty, so the increment has √(0.003² + 0.004²).
    if (config == "BWHV") {
      EXPECT_NEAR(r.num("u_dCm"), 0.005, 1e-15);
    } else {
      EXPECT_EQ(r.f.at("u_dCm"), "");
    }
  }
}

TEST_F(BuildupExport, JsonCarriesTheSameAndFiltersByControlsAndConfigurations) {
  const auto aircraft = campaign();
  const std::string base = "/api/v1/aircraft/" + std::to_string(aircraft) + "/buildup";
  const auto v = boost::json::parse(drain(get(base + "?format=json&de_deg=-10")));
  EXPECT_EQ(v.at("conditions_exported").as_int64(), 12);
  EXPECT_EQ(v.at("conditions_left_out").as_int64(), 0);
  const auto& settings = v.at("control_settings").as_array();
  ASSERT_EQ(settings.size(), 1u);
  EXPECT_EQ(settings[0].at("controls").at("de_deg").as_double(), -10.0);
  ASSERT_EQ(settings[0].at("configurations").as_array().size(), 2u);
  for (const auto& c : v.at("conditions").as_array()) {
    const auto& members = c.at("configurations").as_array();
    ASSERT_EQ(members.size(), 2u);
    EXPECT_EQ(members[0].at("name").as_string(), "B");
    EXPECT_TRUE(members[0].at("increment").is_null());
    EXPECT_EQ(members[1].at("adds").as_string(), "W");
    const double alpha = c.at("alpha_deg").as_double(), beta = c.at("beta_deg").as_double();
    const double omega = c.at("omega_b_2v").as_double();
    EXPECT_NEAR(members[1].at("increment").at("Cn").as_double(), part('W', 5, alpha, beta, omega), 1e-12);
  }

  // BWH and BWHV only, neutral: BWH has no base among them, and the condition BWH
  // missed is left out.
  const auto configs = json_of(get("/api/v1/aircraft/" + std::to_string(aircraft)));
  std::map<std::string, std::int64_t> id;
  for (const auto& c : configs.at("configurations").as_array())
    id[std::string(c.at("name").as_string())] = c.at("id").as_int64();
  const auto w =
      boost::json::parse(drain(get(base + "?format=json&de_deg=0&configurations=" + std::to_string(id.at("BWH")) + "," +
                                   std::to_string(id.at("BWHV")))));
  EXPECT_EQ(w.at("conditions_exported").as_int64(), 11);
  EXPECT_EQ(w.at("conditions_left_out").as_int64(), 1);
  const auto& first = w.at("conditions").as_array().at(0).at("configurations").as_array();
  EXPECT_TRUE(first.at(0).at("increment").is_null());
  EXPECT_EQ(first.at(1).at("adds").as_string(), "V");
}

TEST_F(BuildupExport, BadQueriesAreRefusedNamingTheParameter) {
  const auto aircraft = campaign();
  const std::string base = "/api/v1/aircraft/" + std::to_string(aircraft) + "/buildup";
  auto field_of = [&](const std::string& target) {
    const auto r = get(target);
    expect_problem(r, 422);
    return std::string(json_of(r).at("field").as_string());
  };
  EXPECT_EQ(field_of(base + "?format=xml"), "format");
  EXPECT_EQ(field_of(base + "?de_deg=up"), "de_deg");
  EXPECT_EQ(field_of(base + "?dr_deg=200"), "dr_deg");
  EXPECT_EQ(field_of(base + "?configurations=1,x"), "configurations[1]");
  EXPECT_EQ(field_of(base + "?configurations=999"), "configurations[0]");
  expect_problem(get("/api/v1/aircraft/999/buildup"), 404);
  expect_problem(get(base, std::nullopt), 401);
}

TEST_F(BuildupExport, AnAircraftWithNoPointsExportsAnEmptyTable) {
  const auto aircraft = create_gtm();
  std::vector<std::string> comments;
  const auto rows = parse_csv(drain(get("/api/v1/aircraft/" + std::to_string(aircraft) + "/buildup")), comments);
  EXPECT_TRUE(rows.empty());
  EXPECT_EQ(
      comments.back(),
      "# 0 conditions exported; 0 left out, not measured on every configuration compared at their control setting");
}
