#pragma once
// The recovery insight of docs/DESIGN.md ("Steady-spin prediction"): across the datasets
// of one configuration — one per control setting — is a spin predicted with
// pro-spin, neutral and recovery controls, what that says of recovery, and, below
// the pro-spin mode's α, whether the yawing moment with recovery controls damps the
// rotation or drives it (Cn against Ω̄ in the spin's own sense).
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "analysis/aircraft/aircraft.hpp"
#include "analysis/prediction/spin_prediction.hpp"

namespace rotary::analysis {

enum class ControlRole { neutral, pro_spin, recovery, other };
std::string_view control_role_name(ControlRole r);  // "neutral", "pro_spin", "recovery", "other"

// How a setting acts on a spin in `direction`: the rudder decides, as docs/DESIGN.md reads
// the GTM tables (recovery controls for a right spin are pro-spin for a left one):
// δr with the spin (δr < 0 for a right spin) is pro-spin, against it recovery; all
// controls at zero is neutral; anything else (δe or δa alone) is other.
ControlRole control_role(const ControlSetting& c, SpinDirection direction);

enum class RecoveryVerdict {
  insufficient_data,                   // a pro-spin or a recovery dataset is missing
  no_spin,                             // no stable spin with pro-spin controls
  not_recoverable,                     // a stable spin with recovery controls too
  recoverable,                         // a spin with pro-spin controls only
  recoverable_with_recovery_controls,  // ... and with neutral ones: the recovery controls are needed
};
std::string_view verdict_text(RecoveryVerdict v);  // "insufficient data", "recoverable", …

// One dataset of the configuration: its control setting, the modes predicted from
// it for the mass case in question, and its test points (for the Cn map).
struct RecoveryDataset {
  std::int64_t id = 0;  // the caller's name for it, handed back in the result
  ControlSetting controls;
  std::vector<SpinMode> modes;  // every mode, both directions
  std::span<const TestPoint> points;
};

struct RecoveryInputs {
  std::vector<RecoveryDataset> datasets;
};

// A dataset in the role it plays for one direction.
struct RoleEntry {
  ControlRole role = ControlRole::other;
  std::int64_t dataset_id = 0;
  ControlSetting controls;
  std::vector<SpinMode> stable_modes;  // the direction's stable modes only
  [[nodiscard]] bool spin() const { return !stable_modes.empty(); }
};

// Cn with recovery controls against Ω̄ (spin's sense only) at one tested α, at the β
// nearest zero.
struct CnColumn {
  struct Point {
    double omega_b_2v = 0.0;
    double cn = 0.0;
    bool damping = false;  // Cn opposes the rotation (negative in the spin's sense)
  };
  double alpha_deg = 0.0;
  double beta_deg = 0.0;
  std::vector<Point> points;  // by Ω̄
};

struct DirectionRecovery {
  SpinDirection direction = SpinDirection::right;
  // At most one entry per role, in the order the roles first appear among the
  // datasets; of several datasets in one role the last one counts. No `other`.
  std::vector<RoleEntry> roles;
  RecoveryVerdict verdict = RecoveryVerdict::insufficient_data;
  std::optional<double> pro_spin_alpha_deg;  // α of the first stable pro-spin mode
  std::vector<CnColumn> recovery_cn_map;     // α ≤ pro_spin_alpha_deg, by α
};

// Right, then left.
std::vector<DirectionRecovery> assess_recovery(const RecoveryInputs& in);

}  // namespace rotary::analysis
