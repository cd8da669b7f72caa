# quadmpc-sim (issue: simulator): the MuJoCo robot loader (shared with the dynamics
# cross-checks), the simulation core as a library for the program and the in-process tests,
# and the program itself.
if(NOT QUADMPC_BUILD_SIM)
  return()
endif()
add_subdirectory(mujoco)

# Internal, not installed: it links the internal MuJoCo loader.
add_library(quadmpc_sim_core STATIC
  core/src/sim_config.cpp
  core/src/imu_model.cpp
  core/src/sim_scene.cpp
  core/src/simulation.cpp
  core/src/scenario.cpp
  core/src/ground_truth_csv.cpp
  core/src/sim_dds.cpp
  core/src/sim_options.cpp
  core/src/sim_program.cpp
  core/src/robot_scene.cpp
  core/src/caption.cpp
  core/src/view_controls.cpp
  core/src/live_view.cpp
  core/src/offscreen_renderer.cpp)
target_include_directories(quadmpc_sim_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/core/include)
target_link_libraries(quadmpc_sim_core
  PUBLIC quadmpc_mujoco_robot quadmpc::can quadmpc::dds Eigen3::Eigen
  PRIVATE yaml-cpp)
quadmpc_target_defaults(quadmpc_sim_core)

# Offscreen PNG frames need EGL (Mesa's surfaceless platform) and libpng; without them the
# render event reports that this build cannot render.
find_package(OpenGL COMPONENTS EGL)
find_package(PNG)
if(OpenGL_EGL_FOUND AND PNG_FOUND)
  target_link_libraries(quadmpc_sim_core PRIVATE OpenGL::EGL PNG::PNG)
  target_compile_definitions(quadmpc_sim_core PRIVATE QUADMPC_SIM_HAVE_RENDER)
else()
  message(STATUS "quadmpc-sim: no EGL or libpng, building without offscreen rendering")
endif()

# The live window (--view) needs GLFW (Debian: libglfw3-dev); without it --view says so and the
# simulator runs headless.
find_package(glfw3 3.3 QUIET)
if(TARGET glfw)
  target_link_libraries(quadmpc_sim_core PRIVATE glfw)
  target_compile_definitions(quadmpc_sim_core PRIVATE QUADMPC_SIM_HAVE_VIEW)
else()
  message(STATUS "quadmpc-sim: no GLFW, building without the live view")
endif()

quadmpc_add_tool(quadmpc-sim SOURCES app/main.cpp LIBS quadmpc_sim_core)
add_subdirectory(video)

# Per-step costs (a build target, not a test): build/<dir>/tools/sim/bench/sim_step_bench
if(QUADMPC_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(sim_step_bench bench/sim_step_bench.cpp)
  target_link_libraries(sim_step_bench PRIVATE quadmpc_sim_core benchmark::benchmark)
  target_compile_definitions(sim_step_bench PRIVATE
    QUADMPC_Q12_CONFIG="${PROJECT_SOURCE_DIR}/config/q12.yaml")
  set_target_properties(sim_step_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY
    ${CMAKE_CURRENT_BINARY_DIR}/bench)
  quadmpc_target_defaults(sim_step_bench)
endif()
