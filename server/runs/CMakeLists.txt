# Runs: the ingest of rig streams, the reduction stage that stores points, and the
# run manager (queues per rig, the in-process simulated rig, abort, resume, crash
# recovery). No sockets here: the TCP front end is in server/net.
rotary_library(runs
  SOURCES
    admission.cpp
    in_process_rig.cpp
    ingest_session.cpp
    point_cache.cpp
    prediction_json.cpp
    prediction_service.cpp
    reduction_stage.cpp
    rig_keys.cpp
    run_json.cpp
    run_manager.cpp
    utc_text.cpp
  PUBLIC rotary::acquisition rotary::store rotary::events rotary::json Boost::json spdlog::spdlog)
