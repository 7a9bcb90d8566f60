find_package(benchmark REQUIRED)

add_executable(bare_beast_server bare_beast_server.cpp)
target_link_libraries(bare_beast_server PRIVATE rotary::asio)
rotary_configure_test_target(bare_beast_server)

add_executable(rotary_bench_import bench_import.cpp)
target_link_libraries(rotary_bench_import PRIVATE
  rotary_test_support rotary::client rotary::store rotary::analysis benchmark::benchmark)
rotary_configure_test_target(rotary_bench_import)

add_executable(rotary_bench_router bench_router.cpp)
target_link_libraries(rotary_bench_router PRIVATE rotary_test_support rotary::api benchmark::benchmark)
rotary_configure_test_target(rotary_bench_router)

add_executable(rotary_bench_reduction bench_reduction.cpp)
target_link_libraries(rotary_bench_reduction PRIVATE rotary::acquisition benchmark::benchmark)
rotary_configure_test_target(rotary_bench_reduction)

add_executable(rotary_bench_predictor bench_predictor.cpp)
target_link_libraries(rotary_bench_predictor PRIVATE rotary::analysis benchmark::benchmark)
target_compile_definitions(rotary_bench_predictor PRIVATE ROTARY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
rotary_configure_test_target(rotary_bench_predictor)

add_executable(rotary_bench_sixdof bench_sixdof.cpp)
target_link_libraries(rotary_bench_sixdof PRIVATE rotary::analysis benchmark::benchmark)
target_compile_definitions(rotary_bench_sixdof PRIVATE ROTARY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
rotary_configure_test_target(rotary_bench_sixdof)

# The spin trainer (issue 16): step_trainer for one frame in each phase, and one
# whole Table A2 acceptance. Goal: ≤ 1 µs a frame.
add_executable(rotary_bench_trainer_frame bench_trainer_frame.cpp)
target_link_libraries(rotary_bench_trainer_frame PRIVATE rotary::trainers benchmark::benchmark)
target_compile_definitions(rotary_bench_trainer_frame PRIVATE ROTARY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
rotary_configure_test_target(rotary_bench_trainer_frame)

# Real-time trainer sessions (issue 17): a load tool, not a Google benchmark — N
# sessions over WebSocket at once, the state frames' arrival jitter and the control
# → state latency. run_trainer_session_bench.sh starts a daemon and runs it.
add_executable(rotary_trainer_session_load trainer_session_load.cpp)
target_link_libraries(rotary_trainer_session_load PRIVATE rotary::client rotary::asio Boost::json)
rotary_configure_test_target(rotary_trainer_session_load)
