#include "analysis/trainer/trainer_fit.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "analysis/aircraft/units.hpp"
#include "analysis/atmosphere/atmosphere.hpp"
#include "analysis/trainer/trainer_model.hpp"

namespace rotary::analysis {

namespace {

// A fitted value as the narrow range a flight draws from: ±`fraction` of it (the
// 6-DOF gives one value; the trainer keeps a little variety, as the paper's did).
Range around(double v, double fraction) {
  const double d = std::abs(v) * fraction;
  return {v - d, v + d};
}

Range positive_around(double v, double fraction, double floor) {
  const Range r = around(std::max(v, floor), fraction);
  return {std::max(floor, r.lo), std::max(floor, r.hi)};
}

// The mean altitude of a phase (for the airspeed's density).
double mean_altitude(const SpinTrace& tr, const PhaseMetrics& p) {
  double sum = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < tr.t_s.size(); ++i) {
    if (tr.t_s[i] >= p.start_s && tr.t_s[i] <= p.end_s) sum += tr.altitude_m[i], ++n;
  }
  return n > 0 ? sum / n : tr.altitude_m.front();
}

OscillationSpec spec_of(const Oscillation& o, double period_fallback_s) {
  const double period = o.period_s.value_or(period_fallback_s);
  return {around(o.mean, 0.01), positive_around(o.amplitude, 0.05, 0.0), positive_around(period, 0.05, 0.2)};
}

// The trace's value of a column at time t (the sample at or after it).
double value_at(const std::vector<double>& t, const std::vector<double>& v, double time) {
  const auto it = std::lower_bound(t.begin(), t.end(), time);
  return v[std::min<std::size_t>(static_cast<std::size_t>(it - t.begin()), v.size() - 1)];
}

// T_f: the time a recovery takes from the stage rate to the stop (5°/s, extrapolated
// to zero linearly), read off the recovery flight's turn rate about the vertical.
std::optional<double> final_stage_s(const SpinTrace& tr, double stage_rate_deg_s, double from_s, double stop_s) {
  std::optional<double> crossed;
  for (std::size_t i = 0; i < tr.t_s.size(); ++i) {
    if (tr.t_s[i] < from_s || tr.t_s[i] > stop_s) continue;
    const double rate = std::abs(vertical_turn_rate_rad_s(tr.phi_deg[i] * rad_per_deg, tr.theta_deg[i] * rad_per_deg,
                                                          tr.p_rad_s[i], tr.q_rad_s[i], tr.r_rad_s[i])) *
                        deg_per_rad;
    if (!crossed && rate < stage_rate_deg_s) crossed = tr.t_s[i];
  }
  if (!crossed) return std::nullopt;
  return std::max(0.2, (stop_s - *crossed) * stage_rate_deg_s / (stage_rate_deg_s - 5.0));
}

}  // namespace

bool left_data(const SpinMetrics& m) {
  const PhaseMetrics* rec = m.phase("recovery");
  return rec != nullptr && rec->beyond_data;
}

namespace {

ModeParameters developed_mode(const TrainerFitInputs& in, const PhaseMetrics& dev, const PhaseMetrics* entry) {
  ModeParameters m;
  const double spt = *dev.seconds_per_turn;
  m.seconds_per_turn = around(spt, 0.02);
  m.theta_deg = spec_of(dev.theta_deg, spt);
  m.alpha_deg = spec_of(dev.alpha_deg, spt);
  const double altitude = mean_altitude(in.spin_trace, dev);
  const double k = ias_kt_of_tas(1.0, altitude);  // kt of IAS per m/s of TAS there
  Oscillation ias = dev.velocity_m_s;
  ias.mean *= k;
  ias.amplitude *= k;
  m.ias_kt = spec_of(ias, spt);
  m.ias_kt.mean = positive_around(ias.mean, 0.01, 1.0);
  m.ias_time_constant_s = positive_around(spt, 0.05, 0.5);
  m.height_loss_per_turn_ft = positive_around(dev.height_loss_per_turn_m.value_or(0.0) / m_per_ft, 0.02, 0.0);
  m.phi_period_s = positive_around(dev.phi_deg.period_s.value_or(spt), 0.05, 0.2);
  m.phi_amplitude_deg = positive_around(dev.phi_deg.amplitude, 0.05, 0.0);
  m.phi_amplitude_per_aileron = 0.0;  // the data's roll amplitude with aileron is not fitted: held
  m.phi_amplitude_max_deg = 90.0;
  m.turn_rate_amplitude_deg_s = {0.0, 0.0};
  // The entry: its duration and turns as the 6-DOF's, the roll over a third of it.
  const double entry_s = entry != nullptr ? std::max(1.5, entry->end_s - entry->start_s) : 3.0 * spt;
  m.entry_s = positive_around(entry_s, 0.02, 1.0);
  m.roll_s = positive_around(std::min(entry_s / 3.0, m.entry_s.lo - 0.5), 0.02, 0.3);
  m.entry_turns = {std::max(0.5, entry != nullptr ? std::abs(entry->turns) : 1.0),
                   std::max(0.5, entry != nullptr ? std::abs(entry->turns) : 1.0)};
  m.entry_pitch_up_deg = entry != nullptr ? around(entry->theta_deg.max, 0.02) : Range{10.0, 10.0};
  m.entry_pitch_down_deg = entry != nullptr ? around(entry->theta_deg.min, 0.02) : m.theta_deg.mean;
  m.incipient_phi_amplitude_deg =
      entry != nullptr ? positive_around(std::min(entry->phi_deg.amplitude, 90.0), 0.05, 0.0) : m.phi_amplitude_deg;
  return m;
}

}  // namespace

TrainerParameters fit_trainer(const TrainerFitInputs& in) {
  const PhaseMetrics* dev = in.spin.phase("developed");
  if (dev == nullptr || !dev->seconds_per_turn) {
    throw std::invalid_argument("the 6-DOF spin flight has no developed spin: there is nothing to fit a trainer to");
  }
  if (dev->beyond_data) {
    throw std::invalid_argument("the 6-DOF's developed spin (" + in.spin_source +
                                ") is more than half outside the aerodynamic data: a trainer fitted to held table "
                                "edges would say nothing of the aircraft");
  }
  TrainerParameters p;
  p.name = in.name;
  p.notes = "Fitted by Rotary to the aircraft's 6-DOF flights on its aerodynamic data (provenance: the simulations)";
  p.reference = in.reference;
  p.mass_case = in.mass_case;
  p.normal_flight = NormalFlightKind::sixdof;
  p.gearing = in.gearing;
  p.instruments = {0.0, 1.0, 90.0, 6.0};  // a tunnel model has no cockpit: units are degrees, nothing pegged
  p.entry.aoa_units = std::max(1.0, in.departure_alpha_deg - 0.5);
  p.entry.min_rudder = 0.5;
  p.entry.min_aft_stick = 0.0;
  p.entry.min_trim_deg = p.gearing.trim_min_deg;  // the data have no trim: no trim rule
  p.entry.aileron_entry = 2.0;                    // no aileron entry: the data have no diving spiral
  p.entry.gyration_s = {4.0, 4.0};
  p.entry.gyration_phi_amplitude_deg = {10.0, 10.0};
  p.loading.erect_needs_tanks = false;
  ModeParameters m = developed_mode(in, *dev, in.spin.phase("entry"));
  const double spin_rate = 360.0 / *dev->seconds_per_turn;
  m.stage_rate_deg_s = std::max(10.0, spin_rate / 5.0);
  m.final_stage_s = {1.0, 1.0};
  m.recovery_theta_deg = m.theta_deg.mean;
  m.recovery_alpha_deg = m.alpha_deg.mean;
  m.recovery_ias_kt = m.ias_kt.mean;
  // The pro-spin rudder keeps the spin (the spin flight itself).
  m.recovery.push_back({"pro-spin rudder held", in.spin_source, ControlSense::with_spin, ControlSense::any,
                        StickSense::any, RecoveryEffect::continues, std::nullopt, std::nullopt});
  std::optional<double> fastest;
  for (const auto& f : in.recoveries) {
    RecoveryRule r{f.name, f.source, f.rudder, f.lateral, f.longitudinal, RecoveryEffect::not_covered, {}, {}};
    if (f.covered && f.metrics && left_data(*f.metrics)) {
      r.source = f.source +
                 " left the aerodynamic data in the recovery: its turns would be the held table edges', "
                 "not the aircraft's";
    } else if (f.covered && f.metrics && f.metrics->turns_to_recover) {
      r.effect = RecoveryEffect::recovers;
      // The turns the spin makes before the controls read as the combination are the
      // spin's, not the recovery's.
      const double lead_turns = f.lead_s / *dev->seconds_per_turn;
      r.turns = around(std::max(0.05, *f.metrics->turns_to_recover - lead_turns), 0.02);
      if (!fastest || *f.metrics->turns_to_recover < *fastest) {
        fastest = *f.metrics->turns_to_recover;
        const SpinMetrics& fm = *f.metrics;
        const double stop = *fm.recovered_at_s;
        const PhaseMetrics* rec = fm.phase("recovery");
        if (f.trace && rec != nullptr) {
          if (const auto tf = final_stage_s(*f.trace, m.stage_rate_deg_s, rec->start_s, stop)) {
            m.final_stage_s = around(*tf, 0.02);
          }
          m.recovery_theta_deg = around(value_at(f.trace->t_s, f.trace->theta_deg, stop), 0.02);
          m.recovery_alpha_deg = around(value_at(f.trace->t_s, f.trace->alpha_deg, stop), 0.02);
          const double v = value_at(f.trace->t_s, f.trace->velocity_m_s, stop);
          m.recovery_ias_kt =
              positive_around(ias_kt_of_tas(v, value_at(f.trace->t_s, f.trace->altitude_m, stop)), 0.02, 1.0);
        }
      }
    } else if (f.covered && f.metrics) {
      r.effect = RecoveryEffect::continues;  // flown, and the spin went on
    }
    m.recovery.push_back(std::move(r));
  }
  p.erect_spin = std::move(m);
  validate_trainer(p);
  return p;
}

}  // namespace rotary::analysis
