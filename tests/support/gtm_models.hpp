#pragma once
// The GTM T2 data the 6-DOF tests and benchmark fly: the simulation model (with the
// forced-oscillation tables), the reference geometry and the full-fuel mass case of
// data/gtm-t2/aircraft.json.
#include <memory>
#include <string>

#include "analysis/aero/gtm_t2_model.hpp"
#include "analysis/aircraft/coefficient_table.hpp"
#include "tests/support/test_paths.hpp"

namespace rotary::test {

inline std::shared_ptr<const analysis::BuildupModel> gtm_simulation_model() {
  static const std::string s = read_text(gtm_dir() / "static.csv");
  static const std::string r = read_text(gtm_dir() / "rotary_increment.csv");
  static const std::string e = read_text(gtm_dir() / "elevator_increment.csv");
  static const std::string u = read_text(gtm_dir() / "rudder_increment.csv");
  static const std::string a = read_text(gtm_dir() / "right_aileron_increment.csv");
  static const std::string p = read_text(gtm_dir() / "osc_roll_rate_increment.csv");
  static const std::string q = read_text(gtm_dir() / "osc_pitch_rate_increment.csv");
  static const std::string y = read_text(gtm_dir() / "osc_yaw_rate_increment.csv");
  static const auto model = analysis::make_gtm_t2_simulation_model({s, r, e, u, a}, {p, q, y});
  return model;
}

// The predictor-facing composition (no forced-oscillation terms), from the same files.
inline std::shared_ptr<const analysis::BuildupModel> gtm_predictor_model() {
  static const std::string s = read_text(gtm_dir() / "static.csv");
  static const std::string r = read_text(gtm_dir() / "rotary_increment.csv");
  static const std::string e = read_text(gtm_dir() / "elevator_increment.csv");
  static const std::string u = read_text(gtm_dir() / "rudder_increment.csv");
  static const std::string a = read_text(gtm_dir() / "right_aileron_increment.csv");
  static const auto model = analysis::make_gtm_t2_model({s, r, e, u, a});
  return model;
}

// The points of one of the composed rotary-balance tables (rb_neutral.csv, …).
inline std::vector<analysis::TestPoint> gtm_table_points(const std::string& name) {
  std::vector<analysis::TestPoint> out;
  for (const auto& r : analysis::parse_coefficient_table(read_text(gtm_dir() / name)).rows) out.push_back(r.point);
  return out;
}

inline analysis::ReferenceGeometry gtm_reference() { return {2.08751424, 0.5482951614720001, 0.27898344, 0.25}; }

inline analysis::MassCase gtm_full_fuel() {
  return {"full fuel, gear up", 26.1949593675,       1.65545371695, 6.311332557250001,
          7.57495488665,        0.37149411830000006, 0.2199,        1219.2};
}

}  // namespace rotary::test
