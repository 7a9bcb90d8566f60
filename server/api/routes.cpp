#include "server/api/handler_support.hpp"

namespace rotary::api {

std::vector<Route> api_routes() {
  std::vector<Route> routes;
  add_system_routes(routes);
  add_aircraft_routes(routes);
  add_import_routes(routes);
  add_dataset_routes(routes);
  add_admin_routes(routes);
  add_run_routes(routes);
  add_rig_routes(routes);
  add_event_routes(routes);
  add_prediction_routes(routes);
  add_export_routes(routes);
  add_simulation_routes(routes);
  add_trainer_routes(routes);
  add_trainer_session_routes(routes);
  add_oscillation_routes(routes);
  add_web_routes(routes);
  return routes;
}

}  // namespace rotary::api
