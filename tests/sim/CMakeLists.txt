# Tests of the MuJoCo simulator (issue: simulator). Closed-loop tests run in this process over
# real udp:// buses (label sim); the program is also run as a separate process and heard over
# real Cyclone DDS (label integration).
if(NOT TARGET quadmpc_sim_core)
  return()
endif()

quadmpc_add_gtest(sim_unit_test
  SOURCES config_test.cpp scenario_test.cpp imu_model_test.cpp view_controls_test.cpp
  LIBS quadmpc_sim_core
  LABELS unit
  TIMEOUT 60)

quadmpc_add_gtest(sim_closed_loop_test
  SOURCES closed_loop_test.cpp imu_physics_test.cpp render_test.cpp third_party_test.cpp
    plan_overlay_test.cpp
    collision_geometry_test.cpp
  LIBS quadmpc_sim_core
  LABELS sim
  TIMEOUT 120)
target_include_directories(sim_closed_loop_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/can)

quadmpc_add_gtest(sim_program_test
  SOURCES program_test.cpp
  LIBS quadmpc_sim_core
  LABELS integration
  TIMEOUT 180)
target_include_directories(sim_program_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/can)
target_compile_definitions(sim_program_test PRIVATE
  QUADMPC_SIM_PROGRAM="$<TARGET_FILE:quadmpc-sim>")
add_dependencies(sim_program_test quadmpc-sim)

# The live view (quadmpc-sim --view) on a virtual display, Xvfb (label view; tools/test runs it
# with the rest). Serial: its real-time check must not share the machine with other closed loops.
find_package(X11)
if(X11_FOUND)
  quadmpc_add_gtest(sim_view_test
    SOURCES view_test.cpp x11_display.cpp
    LIBS quadmpc_sim_core X11::X11
    LABELS view integration
    SERIAL
    TIMEOUT 120)
  target_include_directories(sim_view_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/can
    ${PROJECT_SOURCE_DIR}/tests/daemon)
  target_compile_definitions(sim_view_test PRIVATE
    QUADMPC_SIM_PROGRAM="$<TARGET_FILE:quadmpc-sim>")
  add_dependencies(sim_view_test quadmpc-sim)
endif()

# The demo's video (quadmpc-video), from a short recording (label view).
quadmpc_add_gtest(sim_video_test
  SOURCES video_test.cpp
  LIBS quadmpc_sim_video
  LABELS view integration
  TIMEOUT 180)
target_include_directories(sim_video_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/can
  ${PROJECT_SOURCE_DIR}/tests/daemon)
target_compile_definitions(sim_video_test PRIVATE
  QUADMPC_SIM_PROGRAM="$<TARGET_FILE:quadmpc-sim>"
  QUADMPC_VIDEO_PROGRAM="$<TARGET_FILE:quadmpc-video>")
add_dependencies(sim_video_test quadmpc-sim quadmpc-video)
