# quadmpcd — the daemon (issue: daemon).
#
# quadmpc_daemon_core: the daemon's real-time building blocks (policy handoff and evaluation,
# telemetry ring, safety machine, gait scheduler, state estimator, the I/O-free control tick).
# Internal to the daemon and its tests, so it is a plain static library, not installed or
# exported. See README.md.
add_library(quadmpc_daemon_core STATIC
  src/policy.cpp
  src/policy_evaluator.cpp
  src/safety_machine.cpp
  src/gait.cpp
  src/gait_scheduler.cpp
  src/swing_trajectory.cpp
  src/foothold_planner.cpp
  src/command_rate_limiter.cpp
  src/state_estimator.cpp
  src/robot_scale.cpp
  src/control_core.cpp)
target_include_directories(quadmpc_daemon_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(quadmpc_daemon_core PUBLIC quadmpc::dynamics)
quadmpc_target_defaults(quadmpc_daemon_core)

# quadmpc_daemon_config: the config loader, on its own so that its fuzz target (fuzz/) builds
# without the solver.
add_library(quadmpc_daemon_config STATIC src/daemon_config.cpp)
target_include_directories(quadmpc_daemon_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(quadmpc_daemon_config
  PUBLIC quadmpc_daemon_core quadmpc::can quadmpc::dds
  PRIVATE yaml-cpp fmt::fmt)
quadmpc_target_defaults(quadmpc_daemon_config)

# quadmpc_daemon_app: the threads of the process (CAN, DDS, spdlog, systemd); main.cpp is only
# the command line.
find_package(Threads REQUIRED)
find_library(QUADMPC_SYSTEMD_LIBRARY systemd REQUIRED)
add_library(quadmpc_daemon_app STATIC
  src/command_log.cpp
  src/config_file_watch.cpp
  src/control_loop.cpp
  src/daemon_thread.cpp
  src/io_thread.cpp
  src/mpc_planner.cpp
  src/solver_thread.cpp
  src/telemetry_recorder.cpp
  src/viewer_publisher.cpp)
target_include_directories(quadmpc_daemon_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(quadmpc_daemon_app
  PUBLIC quadmpc_daemon_config quadmpc_daemon_core quadmpc::solver quadmpc::can quadmpc::dds
  PRIVATE fmt::fmt spdlog::spdlog ${QUADMPC_SYSTEMD_LIBRARY} Threads::Threads)
quadmpc_target_defaults(quadmpc_daemon_app)

quadmpc_add_tool(quadmpcd SOURCES main.cpp
  LIBS quadmpc_daemon_app spdlog::spdlog ${QUADMPC_SYSTEMD_LIBRARY} Threads::Threads)

if(QUADMPC_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
