# Tests of daemon/'s real-time building blocks (quadmpc_daemon_core). One file per piece.
# The multi-threaded tests carry the single label `threading` (the tsan preset runs them):
# quadmpc_add_gtest cannot pass a list of labels through gtest_discover_tests yet.
quadmpc_add_gtest(daemon_policy_handoff_test SOURCES policy_handoff_test.cpp
  LIBS quadmpc_daemon_core LABELS threading TIMEOUT 60)
quadmpc_add_gtest(daemon_policy_evaluator_test SOURCES policy_evaluator_test.cpp
  LIBS quadmpc_daemon_core)
quadmpc_add_gtest(daemon_safety_machine_test SOURCES safety_machine_test.cpp
  LIBS quadmpc_daemon_core)
quadmpc_add_gtest(daemon_telemetry_ring_test SOURCES telemetry_ring_test.cpp
  LIBS quadmpc_daemon_core LABELS threading TIMEOUT 60)
quadmpc_add_gtest(daemon_telemetry_recorder_test SOURCES telemetry_recorder_test.cpp
  LIBS quadmpc_daemon_app)
quadmpc_add_gtest(daemon_config_file_watch_test SOURCES config_file_watch_test.cpp
  LIBS quadmpc_daemon_app)
quadmpc_add_gtest(daemon_command_log_test SOURCES command_log_test.cpp LIBS quadmpc_daemon_app)
quadmpc_add_gtest(daemon_gait_scheduler_test SOURCES gait_scheduler_test.cpp
  LIBS quadmpc_daemon_core)
quadmpc_add_gtest(daemon_gait_planning_test SOURCES gait_planning_test.cpp
  LIBS quadmpc_daemon_core)
quadmpc_add_gtest(daemon_state_estimator_test SOURCES state_estimator_test.cpp
  LIBS quadmpc_daemon_core)
quadmpc_add_gtest(daemon_control_core_test SOURCES control_core_test.cpp
  LIBS quadmpc_daemon_core)

# quadmpcd itself: the config loader, the control loop against real udp:// buses, and the
# process with quadmpc-sim over real DDS (label sim).
quadmpc_add_gtest(daemon_config_test SOURCES daemon_config_test.cpp
  LIBS quadmpc_daemon_app quadmpc::dynamics)
quadmpc_add_gtest(daemon_control_loop_test SOURCES control_loop_test.cpp
  LIBS quadmpc_daemon_app quadmpc::dynamics TIMEOUT 120)
quadmpc_add_gtest(daemon_mpc_planner_test SOURCES mpc_planner_test.cpp
  LIBS quadmpc_daemon_app quadmpc::dynamics TIMEOUT 120)
quadmpc_add_gtest(daemon_solver_pacing_test SOURCES solver_pacing_test.cpp
  LIBS quadmpc_daemon_app quadmpc::dynamics)
quadmpc_add_gtest(daemon_cli_test SOURCES daemon_cli_test.cpp LABELS integration TIMEOUT 120)
target_compile_definitions(daemon_cli_test PRIVATE QUADMPCD_PROGRAM="$<TARGET_FILE:quadmpcd>")
add_dependencies(daemon_cli_test quadmpcd)
quadmpc_add_gtest(daemon_footprint_test SOURCES daemon_footprint_test.cpp LABELS integration
  TIMEOUT 120)
target_compile_definitions(daemon_footprint_test PRIVATE QUADMPCD_PROGRAM="$<TARGET_FILE:quadmpcd>")
add_dependencies(daemon_footprint_test quadmpcd)
quadmpc_add_gtest(daemon_security_cli_test
  SOURCES daemon_security_cli_test.cpp ${PROJECT_SOURCE_DIR}/tests/security/support/keystore.cpp
  LABELS integration TIMEOUT 120)
target_include_directories(daemon_security_cli_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/security)
target_compile_definitions(daemon_security_cli_test PRIVATE QUADMPCD_PROGRAM="$<TARGET_FILE:quadmpcd>")
add_dependencies(daemon_security_cli_test quadmpcd)

if(TARGET quadmpc-sim AND TARGET quadmpc-ctl)
  # A process test of quadmpcd with quadmpc-sim (daemon_sim_session.hpp): the three programs'
  # paths compiled in, built before it runs, one test at a time.
  function(quadmpc_add_daemon_sim_test name)
    cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LABELS;DEFINITIONS" ${ARGN})
    if(NOT ARG_TIMEOUT)
      set(ARG_TIMEOUT 240)
    endif()
    quadmpc_add_gtest(${name} SOURCES ${ARG_SOURCES}
      LIBS quadmpc::dds Eigen3::Eigen yaml-cpp LABELS ${ARG_LABELS} TIMEOUT ${ARG_TIMEOUT} SERIAL)
    target_compile_definitions(${name} PRIVATE ${ARG_DEFINITIONS}
      QUADMPCD_PROGRAM="$<TARGET_FILE:quadmpcd>"
      QUADMPC_SIM_PROGRAM="$<TARGET_FILE:quadmpc-sim>"
      QUADMPC_CTL_PROGRAM="$<TARGET_FILE:quadmpc-ctl>")
    add_dependencies(${name} quadmpcd quadmpc-sim quadmpc-ctl)
  endfunction()
  quadmpc_add_daemon_sim_test(daemon_sim_test SOURCES daemon_sim_test.cpp LABELS sim)
  # The gait tests of the same file (trot, turn, push): see the note above them.
  quadmpc_add_daemon_sim_test(daemon_sim_gait_test SOURCES daemon_sim_test.cpp
    LABELS sim sim-gait DEFINITIONS QUADMPC_SIM_GAIT_TESTS)
  # lynx and bison (the configs quadmpc-setup wrote): stand, trot at 0.25·sqrt(g·h), sit, exit.
  quadmpc_add_daemon_sim_test(daemon_sim_robots_test SOURCES daemon_sim_robots_test.cpp
    LABELS sim)
  # The daemon's process stopped and continued (issue 18).
  quadmpc_add_daemon_sim_test(daemon_sim_sigstop_test SOURCES daemon_sim_sigstop_test.cpp
    LABELS sim)
  # 15 minutes of the real processes (label soak, outside the default run: tools/soak).
  quadmpc_add_daemon_sim_test(daemon_sim_soak_test SOURCES daemon_sim_soak_test.cpp LABELS soak
    TIMEOUT 1500)
  # The config file edited while the daemon runs (issue 18).
  quadmpc_add_daemon_sim_test(daemon_sim_config_change_test
    SOURCES daemon_sim_config_change_test.cpp LABELS sim)
  # A full disk under --record (issue 18).
  quadmpc_add_daemon_sim_test(daemon_sim_full_disk_test SOURCES daemon_sim_full_disk_test.cpp
    LABELS sim)
  # ProxDDP as the MPC on a slippery floor (issue 16).
  quadmpc_add_daemon_sim_test(daemon_sim_proxddp_test SOURCES daemon_sim_proxddp_test.cpp
    LABELS sim)
  # The closed loop with every process under DDS Security (tools/keys/quadmpc-keys).
  quadmpc_add_daemon_sim_test(daemon_sim_secure_test
    SOURCES daemon_sim_secure_test.cpp ${PROJECT_SOURCE_DIR}/tests/security/support/keystore.cpp
    LABELS sim)
  target_include_directories(daemon_sim_secure_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/security)
  # A 10 kHz flood of bad commands against the daemon (issue 18, log hygiene).
  quadmpc_add_daemon_sim_test(daemon_sim_flood_test SOURCES daemon_sim_flood_test.cpp
    LABELS sim)
  # What RViz2 sees, read with the ROS 2 reference types of tests/dds (ros2_reference.idl).
  quadmpc_add_daemon_sim_test(daemon_sim_viewer_test
    SOURCES daemon_sim_viewer_test.cpp $<TARGET_OBJECTS:quadmpc_test_ros2_reference>
    LABELS sim)
  target_include_directories(daemon_sim_viewer_test PRIVATE ${CMAKE_BINARY_DIR}/tests/dds)
  add_dependencies(daemon_sim_viewer_test quadmpc_test_ros2_reference_idl_generate)
endif()
