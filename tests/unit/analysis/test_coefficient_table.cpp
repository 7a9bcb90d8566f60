#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "analysis/aircraft/coefficient_table.hpp"
#include "analysis/aircraft/units.hpp"
#include "analysis/text/number_text.hpp"
#include "tests/support/test_paths.hpp"

using namespace rotary::analysis;
using Kind = TableError::Kind;

namespace {

const std::string header = "alpha_deg,beta_deg,omega_b_2v,CX,CY,CZ,Cl,Cm,Cn\n";

// Runs the parser and returns the error it must raise.
TableError error_of(const std::string& csv) {
  try {
    parse_coefficient_table(csv);
  } catch (const TableError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << csv;
  return TableError(Kind::syntax, 0, 0, "", "none");
}

}  // namespace

TEST(CoefficientTable, ParsesTheGtmNeutralTable) {
  const auto table = parse_coefficient_table(rotary::test::read_text(rotary::test::gtm_dir() / "rb_neutral.csv"));
  ASSERT_EQ(table.rows.size(), 4347u);
  EXPECT_TRUE(table.has_config_column);
  EXPECT_FALSE(table.has_uncertainty);
  const auto& first = table.rows.front();
  EXPECT_EQ(first.line, 4);  // two comment lines and the header before it
  EXPECT_EQ(first.config, "complete");
  EXPECT_DOUBLE_EQ(first.point.alpha_deg, 0.0);
  EXPECT_DOUBLE_EQ(first.point.beta_deg, -45.0);
  EXPECT_DOUBLE_EQ(first.point.omega_b_2v, -0.5);
  EXPECT_DOUBLE_EQ(first.point.coefficients.cx, -0.027913);
  EXPECT_DOUBLE_EQ(first.point.coefficients.cm, -1.74376);
  EXPECT_DOUBLE_EQ(first.point.lift_drag.c_drag, 0.610989);
}

// Every real table gives both force pairs; all of its rows must pass the agreement
// check, which shows the tolerance is no tighter than 6-digit printing allows.
TEST(CoefficientTable, AllGtmTablesPassTheForcePairAgreementCheck) {
  for (const char* name : {"rb_neutral.csv", "rb_prospin_right.csv", "rb_recovery_right.csv", "rb_rudder_right.csv"}) {
    const auto table = parse_coefficient_table(rotary::test::read_text(rotary::test::gtm_dir() / name));
    EXPECT_EQ(table.rows.size(), 4347u) << name;
  }
}

TEST(CoefficientTable, ComputesLiftAndDragFromBodyForces) {
  const auto t = parse_coefficient_table(header + "30,10,0.1,-0.2,0.05,-1.1,0.01,-0.02,0.003\n");
  const auto& p = t.rows.at(0).point;
  const LiftDrag expected = lift_drag_from_body(30 * rad_per_deg, 10 * rad_per_deg, -0.2, 0.05, -1.1);
  EXPECT_DOUBLE_EQ(p.lift_drag.c_lift, expected.c_lift);
  EXPECT_DOUBLE_EQ(p.lift_drag.c_drag, expected.c_drag);
  EXPECT_DOUBLE_EQ(p.controls.de_deg, 0.0);  // absent controls default to 0
}

TEST(CoefficientTable, RecoversBodyForcesFromLiftAndDrag) {
  const LiftDrag w = lift_drag_from_body(40 * rad_per_deg, -5 * rad_per_deg, -0.15, 0.02, -1.3);
  const std::string csv = "alpha_deg,beta_deg,omega_b_2v,CL,CD,CY,Cl,Cm,Cn,de_deg\n40,-5,0.2," +
                          format_shortest(w.c_lift) + "," + format_shortest(w.c_drag) + ",0.02,0,0,0,-10\n";
  const auto t = parse_coefficient_table(csv);
  const auto& p = t.rows.at(0).point;
  EXPECT_NEAR(p.coefficients.cx, -0.15, 1e-14);
  EXPECT_NEAR(p.coefficients.cz, -1.3, 1e-14);
  EXPECT_DOUBLE_EQ(p.controls.de_deg, -10.0);
}

TEST(CoefficientTable, WriteThenParseGivesTheSameDoubles) {
  const auto table = parse_coefficient_table(rotary::test::read_text(rotary::test::gtm_dir() / "rb_prospin_right.csv"));
  std::string out;
  append_table_header(out, false);
  for (const auto& r : table.rows) append_table_row(out, r.config, r.point, false);
  const auto again = parse_coefficient_table(out);
  ASSERT_EQ(again.rows.size(), table.rows.size());
  for (std::size_t i = 0; i < table.rows.size(); ++i) {
    const auto& a = table.rows[i].point;
    const auto& b = again.rows[i].point;
    ASSERT_EQ(a.coefficients.as_array(), b.coefficients.as_array()) << "row " << i;
    ASSERT_EQ(a.lift_drag.c_lift, b.lift_drag.c_lift);
    ASSERT_EQ(a.controls, b.controls);
    ASSERT_EQ(again.rows[i].config, table.rows[i].config);
  }
}

TEST(CoefficientTable, UncertaintyColumnsRoundTripAndMayBeEmptyPerRow) {
  TestPoint p;
  p.alpha_deg = 20;
  p.coefficients = {0.1, 0.2, -0.3, 0.01, -0.02, 0.03};
  p.lift_drag = lift_drag_from_body(20 * rad_per_deg, 0, 0.1, 0.2, -0.3);
  p.uncertainty = std::array<double, 6>{1e-3, 2e-3, 3e-3, 1e-4, 2e-4, 3e-4};
  TestPoint q = p;
  q.uncertainty.reset();
  std::string out;
  append_table_header(out, true);
  append_table_row(out, "B,W", p, true);
  append_table_row(out, "BW", q, true);
  const auto t = parse_coefficient_table(out);
  ASSERT_TRUE(t.has_uncertainty);
  EXPECT_EQ(t.rows[0].config, "B,W");
  ASSERT_TRUE(t.rows[0].point.uncertainty.has_value());
  EXPECT_EQ(*t.rows[0].point.uncertainty, *p.uncertainty);
  EXPECT_FALSE(t.rows[1].point.uncertainty.has_value());
}

struct BadCase {
  const char* name;
  std::string csv;
  Kind kind;
  int line;
  int column;
  const char* field;
};

class CoefficientTableErrors : public ::testing::TestWithParam<BadCase> {};

TEST_P(CoefficientTableErrors, NamesLineColumnAndField) {
  const BadCase& c = GetParam();
  const TableError e = error_of(c.csv);
  EXPECT_EQ(e.kind(), c.kind) << e.what();
  EXPECT_EQ(e.line(), c.line) << e.what();
  EXPECT_EQ(e.column(), c.column) << e.what();
  EXPECT_EQ(e.field(), c.field) << e.what();
}

INSTANTIATE_TEST_SUITE_P(
    Rows, CoefficientTableErrors,
    ::testing::Values(
        BadCase{"empty", "", Kind::syntax, 1, 0, ""}, BadCase{"only_comments", "# nothing\n", Kind::syntax, 1, 0, ""},
        BadCase{"no_rows", header, Kind::syntax, 1, 0, ""},
        BadCase{"unknown_column", "alpha_deg,beta_deg,omega_b_2v,CX,CY,CZ,Cl,Cm,Cn,Cmq\n", Kind::syntax, 1, 10, "Cmq"},
        BadCase{"duplicate_column", "alpha_deg,alpha_deg\n", Kind::syntax, 1, 2, "alpha_deg"},
        BadCase{"missing_required", "alpha_deg,beta_deg,CX,CY,CZ,Cl,Cm,Cn\n1,2,3,4,5,6,7,8\n", Kind::syntax, 1, 0,
                "omega_b_2v"},
        BadCase{"no_force_pair", "alpha_deg,beta_deg,omega_b_2v,CY,Cl,Cm,Cn\n0,0,0,0,0,0,0\n", Kind::syntax, 1, 0,
                "CX"},
        BadCase{"half_body_pair", "alpha_deg,beta_deg,omega_b_2v,CX,CY,Cl,Cm,Cn\n0,0,0,0,0,0,0,0\n", Kind::syntax, 1, 4,
                "CX"},
        BadCase{"half_wind_pair", "alpha_deg,beta_deg,omega_b_2v,CX,CY,CZ,Cl,Cm,Cn,CD\n0,0,0,0,0,0,0,0,0,0\n",
                Kind::syntax, 1, 10, "CD"},
        BadCase{"partial_uncertainty", "alpha_deg,beta_deg,omega_b_2v,CX,CY,CZ,Cl,Cm,Cn,u_CX\n", Kind::syntax, 1, 0,
                "u_CX"},
        BadCase{"too_few_fields", header + "0,0,0,0,0,0,0,0,0\n1,2,3\n", Kind::syntax, 3, 3, ""},
        BadCase{"too_many_fields", header + "0,0,0,0,0,0,0,0,0,9\n", Kind::syntax, 2, 10, ""},
        BadCase{"not_a_number", header + "0,0,0,0,0,abc,0,0,0\n", Kind::syntax, 2, 6, "CZ"},
        BadCase{"empty_value", header + "0,0,,0,0,0,0,0,0\n", Kind::syntax, 2, 3, "omega_b_2v"},
        BadCase{"comma_decimal", header + "0,0,0,\"0,5\",0,0,0,0,0\n", Kind::syntax, 2, 4, "CX"},
        BadCase{"nan", header + "0,0,0,0,0,0,nan,0,0\n", Kind::value, 2, 7, "Cl"},
        BadCase{"infinity", header + "0,0,0,0,inf,0,0,0,0\n", Kind::value, 2, 5, "CY"},
        BadCase{"alpha_out_of_range", header + "0,0,0,0,0,0,0,0,0\n181,0,0,0,0,0,0,0,0\n", Kind::value, 3, 1,
                "alpha_deg"},
        BadCase{"beta_out_of_range", header + "0,-91,0,0,0,0,0,0,0\n", Kind::value, 2, 2, "beta_deg"},
        BadCase{"omega_too_large", header + "10,0,2.5,0,0,0,0,0,0\n", Kind::value, 2, 3, "omega_b_2v"},
        BadCase{"control_out_of_range",
                "alpha_deg,beta_deg,omega_b_2v,CX,CY,CZ,Cl,Cm,Cn,dr_deg\n0,0,0,0,0,0,0,0,0,95\n", Kind::value, 2, 10,
                "dr_deg"},
        BadCase{"pairs_disagree",
                "alpha_deg,beta_deg,omega_b_2v,CX,CY,CZ,Cl,Cm,Cn,CL,CD\n0,0,0,-0.03,0,-0.5,0,0,0,0.6,0.03\n",
                Kind::value, 2, 10, "CL"},
        BadCase{"negative_uncertainty",
                "alpha_deg,beta_deg,omega_b_2v,CX,CY,CZ,Cl,Cm,Cn,u_CX,u_CY,u_CZ,u_Cl,u_Cm,u_Cn\n"
                "0,0,0,0,0,0,0,0,0,0.1,0.1,-0.1,0.1,0.1,0.1\n",
                Kind::value, 2, 12, "u_CZ"},
        BadCase{"wind_pair_at_beta_90", "alpha_deg,beta_deg,omega_b_2v,CL,CD,CY,Cl,Cm,Cn\n10,90,0,0.5,0.1,0,0,0,0\n",
                Kind::value, 2, 2, "beta_deg"},
        BadCase{"empty_config", "config,alpha_deg,beta_deg,omega_b_2v,CX,CY,CZ,Cl,Cm,Cn\n,0,0,0,0,0,0,0,0,0\n",
                Kind::value, 2, 1, "config"},
        BadCase{"unterminated_quote", "config," + header.substr(0, header.size() - 1) + "\n\"BW,0,0,0,0,0,0,0,0,0\n",
                Kind::syntax, 2, 1, ""}),
    [](const ::testing::TestParamInfo<BadCase>& p) { return std::string(p.param.name); });
