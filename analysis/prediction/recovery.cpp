#include "analysis/prediction/recovery.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "analysis/text/enum_names.hpp"

namespace rotary::analysis {
namespace {

constexpr EnumNames<ControlRole, 4> role_names{{{{ControlRole::neutral, "neutral"},
                                                 {ControlRole::pro_spin, "pro_spin"},
                                                 {ControlRole::recovery, "recovery"},
                                                 {ControlRole::other, "other"}}}};
constexpr EnumNames<RecoveryVerdict, 5> verdict_names{
    {{{RecoveryVerdict::insufficient_data, "insufficient data"},
      {RecoveryVerdict::no_spin, "no spin"},
      {RecoveryVerdict::not_recoverable, "not recoverable"},
      {RecoveryVerdict::recoverable, "recoverable"},
      {RecoveryVerdict::recoverable_with_recovery_controls, "recoverable with recovery controls"}}}};

double sign_of(SpinDirection d) { return d == SpinDirection::right ? 1.0 : -1.0; }

std::vector<SpinMode> stable_modes(const std::vector<SpinMode>& modes, SpinDirection d) {
  std::vector<SpinMode> out;
  for (const auto& m : modes) {
    if (m.direction == d && m.stable) out.push_back(m);
  }
  return out;
}

// Present roles; of several datasets in one role the last wins, in the place the
// role first took.
std::vector<RoleEntry> roles_of(const RecoveryInputs& in, SpinDirection d, const RecoveryDataset** recovery_dataset) {
  std::vector<RoleEntry> roles;
  for (const auto& ds : in.datasets) {
    const ControlRole role = control_role(ds.controls, d);
    if (role == ControlRole::other) continue;
    RoleEntry e{role, ds.id, ds.controls, stable_modes(ds.modes, d)};
    const auto same = std::find_if(roles.begin(), roles.end(), [&](const RoleEntry& r) { return r.role == role; });
    if (same == roles.end()) {
      roles.push_back(std::move(e));
    } else {
      *same = std::move(e);
    }
    if (role == ControlRole::recovery) *recovery_dataset = &ds;
  }
  return roles;
}

std::optional<bool> spins_with(const std::vector<RoleEntry>& roles, ControlRole role) {
  for (const auto& r : roles) {
    if (r.role == role) return r.spin();
  }
  return std::nullopt;
}

// The paper's reading: a spin with pro-spin controls and none with recovery ones is
// recoverable; if neutral controls spin as well, it takes the recovery controls.
RecoveryVerdict verdict_of(const std::vector<RoleEntry>& roles) {
  const auto pro = spins_with(roles, ControlRole::pro_spin);
  const auto rec = spins_with(roles, ControlRole::recovery);
  const auto neu = spins_with(roles, ControlRole::neutral);
  if (!pro || !rec) return RecoveryVerdict::insufficient_data;
  if (!*pro) return RecoveryVerdict::no_spin;
  if (*rec) return RecoveryVerdict::not_recoverable;
  return (neu && *neu) ? RecoveryVerdict::recoverable_with_recovery_controls : RecoveryVerdict::recoverable;
}

std::vector<CnColumn> cn_map(std::span<const TestPoint> points, double up_to_alpha_deg, SpinDirection d) {
  const double sign = sign_of(d);
  std::map<double, std::map<double, std::vector<std::pair<double, double>>>> grid;  // α → β → (Ω̄, Cn)
  for (const auto& p : points) {
    if (p.alpha_deg <= up_to_alpha_deg && p.omega_b_2v * sign > 0.0) {
      grid[p.alpha_deg][p.beta_deg].emplace_back(p.omega_b_2v, p.coefficients.cn);
    }
  }
  std::vector<CnColumn> out;
  for (auto& [alpha, betas] : grid) {
    auto& [beta, column] = *std::min_element(
        betas.begin(), betas.end(), [](const auto& a, const auto& b) { return std::abs(a.first) < std::abs(b.first); });
    std::sort(column.begin(), column.end());
    CnColumn c{alpha, beta, {}};
    for (const auto& [w, cn] : column) c.points.push_back({w, cn, cn * sign < 0.0});
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace

std::string_view control_role_name(ControlRole r) { return role_names.name(r); }

ControlRole control_role(const ControlSetting& c, SpinDirection direction) {
  if (c.de_deg == 0.0 && c.da_deg == 0.0 && c.dr_deg == 0.0) return ControlRole::neutral;
  const double rudder_with_spin = -sign_of(direction) * c.dr_deg;
  if (rudder_with_spin > 0.0) return ControlRole::pro_spin;
  if (rudder_with_spin < 0.0) return ControlRole::recovery;
  return ControlRole::other;
}

std::string_view verdict_text(RecoveryVerdict v) { return verdict_names.name(v); }

std::vector<DirectionRecovery> assess_recovery(const RecoveryInputs& in) {
  std::vector<DirectionRecovery> out;
  for (const auto d : {SpinDirection::right, SpinDirection::left}) {
    DirectionRecovery r;
    r.direction = d;
    const RecoveryDataset* recovery_dataset = nullptr;
    r.roles = roles_of(in, d, &recovery_dataset);
    r.verdict = verdict_of(r.roles);
    for (const auto& e : r.roles) {
      if (e.role == ControlRole::pro_spin && e.spin()) r.pro_spin_alpha_deg = e.stable_modes.front().alpha_deg;
    }
    if (recovery_dataset != nullptr && r.pro_spin_alpha_deg) {
      r.recovery_cn_map = cn_map(recovery_dataset->points, *r.pro_spin_alpha_deg, d);
    }
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace rotary::analysis
