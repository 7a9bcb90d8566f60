#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "analysis/aircraft/coefficients.hpp"
#include "analysis/aircraft/units.hpp"

using namespace rotary::analysis;

namespace {}

// At zero incidence the wind and body axes coincide up to sign: lift is −CZ, drag −CX.
TEST(WindAxes, ZeroIncidenceIsASignChange) {
  const LiftDrag w = lift_drag_from_body(0.0, 0.0, -0.03, 0.0, -0.5);
  EXPECT_DOUBLE_EQ(w.c_lift, 0.5);
  EXPECT_DOUBLE_EQ(w.c_drag, 0.03);
}

// Nose straight into the wind from below (α = 90°): the axial force is the lift and
// the normal force is the drag.
TEST(WindAxes, NinetyDegreesSwapsAxialAndNormal) {
  const LiftDrag w = lift_drag_from_body(90.0 * rad_per_deg, 0.0, 0.2, 0.0, -1.1);
  EXPECT_NEAR(w.c_lift, 0.2, 1e-15);
  EXPECT_NEAR(w.c_drag, 1.1, 1e-15);
}

// The resultant force in the plane of symmetry has the same magnitude in both axes.
TEST(WindAxes, MagnitudeIsPreservedAtZeroSideslip) {
  for (double a = -170.0; a <= 170.0; a += 10.0) {
    const double cx = 0.12;
    const double cz = -0.9;
    const LiftDrag w = lift_drag_from_body(a * rad_per_deg, 0.0, cx, 0.0, cz);
    EXPECT_NEAR(std::hypot(w.c_lift, w.c_drag), std::hypot(cx, cz), 1e-14) << "alpha " << a;
  }
}

TEST(WindAxes, InverseRecoversBodyForcesOverTheEnvelope) {
  for (double a = -180.0; a <= 180.0; a += 15.0) {
    for (double b = -85.0; b <= 85.0; b += 17.0) {
      const double cx = -0.07 + 0.001 * a;
      const double cy = 0.3 - 0.002 * b;
      const double cz = -1.2 + 0.004 * b;
      const LiftDrag w = lift_drag_from_body(a * rad_per_deg, b * rad_per_deg, cx, cy, cz);
      const auto back = axial_normal_from_lift_drag(a * rad_per_deg, b * rad_per_deg, w.c_lift, w.c_drag, cy);
      ASSERT_TRUE(back.has_value());
      // cos β ≥ cos 85° ≈ 0.087 amplifies rounding by at most ~12×.
      EXPECT_NEAR(back->cx, cx, 1e-13) << a << " " << b;
      EXPECT_NEAR(back->cz, cz, 1e-13) << a << " " << b;
    }
  }
}

TEST(WindAxes, InverseRefusesNinetyDegreesSideslip) {
  EXPECT_FALSE(axial_normal_from_lift_drag(0.3, 90.0 * rad_per_deg, 0.5, 0.2, 0.1).has_value());
}
