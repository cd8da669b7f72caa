# Google Benchmarks of the daemon's real-time pieces (build targets, not tests).
find_package(benchmark REQUIRED)
add_executable(quadmpc_daemon_bench
  policy_handoff_bench.cpp policy_evaluator_bench.cpp state_estimator_bench.cpp
  control_tick_bench.cpp)
target_link_libraries(quadmpc_daemon_bench PRIVATE quadmpc_daemon_core benchmark::benchmark_main)
target_compile_definitions(quadmpc_daemon_bench PRIVATE
  QUADMPC_DEFAULT_URDF="${PROJECT_SOURCE_DIR}/config/robots/q12/robot.urdf")
quadmpc_target_defaults(quadmpc_daemon_bench)

# The control loop's tick with its CAN I/O on udp:// buses (the whole control-thread work).
add_executable(quadmpc_daemon_loop_bench control_loop_bench.cpp)
target_link_libraries(quadmpc_daemon_loop_bench PRIVATE quadmpc_daemon_app quadmpc::dynamics
  benchmark::benchmark_main)
target_compile_definitions(quadmpc_daemon_loop_bench PRIVATE
  QUADMPC_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/config/q12.yaml")
quadmpc_target_defaults(quadmpc_daemon_loop_bench)

# One solver-thread cycle with the shipped config: the MPC's achievable rate on one core.
add_executable(quadmpc_daemon_planner_bench mpc_planner_bench.cpp)
target_link_libraries(quadmpc_daemon_planner_bench PRIVATE quadmpc_daemon_app
  benchmark::benchmark)
target_compile_definitions(quadmpc_daemon_planner_bench PRIVATE
  QUADMPC_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/config/q12.yaml")
quadmpc_target_defaults(quadmpc_daemon_planner_bench)
