#include "server/simulations/gtm_t2_aero.hpp"

#include "analysis/aero/gtm_t2_model.hpp"
#include "data/gtm_t2.hpp"

namespace rotary::simulations {

analysis::AeroModelPtr gtm_t2_simulation_model() {
  static const analysis::AeroModelPtr model = analysis::make_gtm_t2_simulation_model(
      {data::gtm_t2_file("static.csv"), data::gtm_t2_file("rotary_increment.csv"),
       data::gtm_t2_file("elevator_increment.csv"), data::gtm_t2_file("rudder_increment.csv"),
       data::gtm_t2_file("right_aileron_increment.csv")},
      {data::gtm_t2_file("osc_roll_rate_increment.csv"), data::gtm_t2_file("osc_pitch_rate_increment.csv"),
       data::gtm_t2_file("osc_yaw_rate_increment.csv")});
  return model;
}

}  // namespace rotary::simulations
