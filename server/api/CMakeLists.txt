# Request handling as pure functions: routing, auth, validation, JSON, problems.
# No sockets and no Asio/Beast here, so it compiles fast and tests without a network.
rotary_embed_files(rotary_api_assets
  NAMESPACE rotary::api
  FUNCTION api_asset_files
  FILES
    openapi.json)

rotary_library(api
  SOURCES
    assets.cpp
    auth.cpp
    buildup_export.cpp
    handlers_admin.cpp
    handlers_aircraft.cpp
    handlers_datasets.cpp
    handlers_events.cpp
    handlers_exports.cpp
    handlers_import.cpp
    handlers_oscillation.cpp
    handlers_predictions.cpp
    handlers_rigs.cpp
    handlers_runs.cpp
    handlers_simulations.cpp
    handlers_system.cpp
    handlers_trainer_sessions.cpp
    handlers_trainers.cpp
    handlers_web.cpp
    http_types.cpp
    idempotency.cpp
    json_codec.cpp
    json_input.cpp
    metrics.cpp
    problem.cpp
    router.cpp
    routes.cpp
    url.cpp
    web_root.cpp
  PUBLIC rotary::json rotary::store rotary::runs rotary::simulations rotary::trainers rotary::events rotary::analysis
    Boost::json spdlog::spdlog
  PRIVATE rotary_api_assets OpenSSL::Crypto)
