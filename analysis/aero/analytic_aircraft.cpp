#include "analysis/aero/analytic_aircraft.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "analysis/aircraft/units.hpp"

namespace rotary::analysis {
namespace {

// 0 below `from`, 1 above `to`, smooth in between.
double smoothstep(double x, double from, double to) {
  const double t = std::clamp((x - from) / (to - from), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

// Separation: 0 for attached flow, 1 for fully stalled, around |α| = 16°.
double stall_blend(double alpha_deg, double stall_deg) {
  return 1.0 / (1.0 + std::exp(-(std::abs(alpha_deg) - stall_deg) / 2.0));
}

// Rotary-balance data are strongly nonlinear in Ω̄; the effects saturate.
double rate_shape(double omega_b_2v) { return 0.3 * std::tanh(omega_b_2v / 0.3); }

double normal_force(double alpha_rad, double slope, double sigma) {
  const double s = std::sin(alpha_rad);
  return (1.0 - sigma) * slope * s * std::cos(alpha_rad) + sigma * 1.2 * s * std::sqrt(std::abs(s));
}

}  // namespace

AnalyticAircraft::AnalyticAircraft(std::vector<std::string> components) : components_(std::move(components)) {
  for (const auto& c : components_) {
    if (c == "B") {
      body_ = true;
    } else if (c == "W") {
      wing_ = true;
    } else if (c == "H") {
      htail_ = true;
    } else if (c == "V") {
      vtail_ = true;
    } else {
      throw std::invalid_argument("the analytic aircraft has no component '" + c + "' (it has B, W, H, V)");
    }
  }
}

BodyCoefficients AnalyticAircraft::coefficients(const FlowState& f) const {
  const double a = f.alpha_deg * rad_per_deg;
  const double b = f.beta_deg * rad_per_deg;
  const double sa = std::sin(a);
  const double ca = std::cos(a);
  const double sb = std::sin(b);
  const double cb = std::cos(b);
  const double w = rate_shape(f.omega_b_2v);
  const double p_hat = w * ca * cb;  // roll and yaw rates of the rotation, shaped
  const double r_hat = w * sa * cb;
  BodyCoefficients c;

  if (body_) {
    c.cx += -0.02;
    c.cz += -0.12 * sa * std::abs(sa);
    c.cy += -0.10 * sb - 0.25 * sb * std::abs(sb);
    c.cm += 0.05 * std::sin(2.0 * a);
    c.cn += -0.04 * sb - 0.02 * r_hat;
  }
  if (wing_) {
    const double sigma = stall_blend(f.alpha_deg, 16.0);
    const double cn_w = normal_force(a, 4.5, sigma);
    const double band = std::exp(-std::pow((f.alpha_deg - 32.0) / 9.0, 2.0));
    c.cz += -cn_w;
    c.cx += -0.015 + 0.9 * (1.0 - sigma) * 4.5 * sa * sa;
    c.cm += -0.02 - 0.12 * sigma * sa;
    c.cl += -0.08 * sb * (1.0 - 0.5 * sigma);
    // Roll damping −0.45 attached; +0.45 at the heart of the autorotation band.
    c.cl += (-0.45 * (1.0 - sigma) + 0.9 * band) * p_hat;
    c.cn += 0.06 * band * w;  // the stalled wing's pro-spin yawing moment
    // Right aileron (TE down +): less roll on the right, adverse yaw.
    const double da = f.controls.da_deg * rad_per_deg;
    c.cl += -0.08 * da * (1.0 - 0.6 * sigma);
    c.cn += 0.01 * da;
  }
  if (htail_) {
    const double sigma_w = stall_blend(f.alpha_deg, 16.0);
    const double alpha_t = a - 0.4 * a * (1.0 - sigma_w) + 0.5 * f.controls.de_deg * rad_per_deg;
    const double sigma_t = stall_blend(alpha_t / rad_per_deg, 20.0);
    const double cn_h = 0.2 * normal_force(alpha_t, 4.0, sigma_t);
    c.cz += -cn_h;
    c.cx += -0.004;
    c.cm += -3.0 * cn_h;
  }
  if (vtail_) {
    const double shield = htail_ ? smoothstep(f.alpha_deg, 25.0, 45.0) : 0.0;
    const double fin = 1.0 - 0.7 * shield;
    const double rudder = 1.0 - 0.8 * shield;
    const double beta_v = b - 2.0 * 0.4 * r_hat;  // sidewash from the yaw rate at the tail
    const double cy_v = 0.15 * 3.0 * (-fin * std::sin(beta_v) + rudder * 0.5 * f.controls.dr_deg * rad_per_deg);
    c.cy += cy_v;
    c.cn += -0.4 * cy_v;
    c.cl += 0.1 * cy_v;
    c.cx += -0.003;
  }
  return c;
}

}  // namespace rotary::analysis
