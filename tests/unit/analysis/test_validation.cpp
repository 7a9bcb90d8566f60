#include <gtest/gtest.h>

#include <cmath>

#include "analysis/aircraft/validation.hpp"

using namespace rotary::analysis;

namespace {

MassCase gtm_mass_case() {
  return {"full fuel",   26.1949593675,       1.65545371695, 6.311332557250001,
          7.57495488665, 0.37149411830000006, 0.2199,        1219.2};
}

std::string field_of(const std::optional<FieldProblem>& p) { return p ? p->field : "(none)"; }

}  // namespace

TEST(Validation, TheGtmMassCaseIsPlausible) { EXPECT_FALSE(check_mass_case(gtm_mass_case()).has_value()); }

TEST(Validation, MassCaseProblemsNameTheirField) {
  auto m = gtm_mass_case();
  m.mass_kg = 0;
  EXPECT_EQ(field_of(check_mass_case(m)), "mass_kg");
  m = gtm_mass_case();
  m.iyy_kg_m2 = -1;
  auto p = check_mass_case(m);
  EXPECT_EQ(field_of(p), "iyy_kg_m2");
  EXPECT_EQ(p->message, "must not be negative");
  m = gtm_mass_case();
  m.izz_kg_m2 = 9.0;  // > Ixx + Iyy = 7.97: no rigid body
  EXPECT_EQ(field_of(check_mass_case(m)), "izz_kg_m2");
  m = gtm_mass_case();
  m.ixz_kg_m2 = 4.0;  // Ixz² > Ixx·Izz: not positive definite
  EXPECT_EQ(field_of(check_mass_case(m)), "ixz_kg_m2");
  m = gtm_mass_case();
  m.altitude_m = 25000;
  EXPECT_EQ(field_of(check_mass_case(m)), "altitude_m");
  m = gtm_mass_case();
  m.name.clear();
  EXPECT_EQ(field_of(check_mass_case(m)), "name");
}

TEST(Validation, ReferenceGeometryMustBePositive) {
  EXPECT_FALSE(check_reference({2.0, 0.5, 0.28, 0.25}).has_value());
  EXPECT_EQ(field_of(check_reference({-2.0, 0.5, 0.28, 0.25})), "span_m");
  EXPECT_EQ(field_of(check_reference({2.0, 0.0, 0.28, 0.25})), "area_m2");
  EXPECT_EQ(field_of(check_reference({2.0, 0.5, std::nan(""), 0.25})), "chord_m");
  EXPECT_EQ(field_of(check_reference({2.0, 0.5, 0.28, 25.0})), "mrc_x_frac_chord");  // percent, not fraction
}
