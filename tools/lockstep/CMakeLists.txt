# quadmpc-lockstep: the daemon's control and MPC path against the MuJoCo robot on simulated
# time (tuning, and the lockstep closed-loop tests in tests/lockstep). Needs the simulator.
if(NOT QUADMPC_BUILD_SIM)
  return()
endif()
add_library(quadmpc_lockstep STATIC lockstep.cpp)
target_include_directories(quadmpc_lockstep PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(quadmpc_lockstep PUBLIC quadmpc_daemon_app quadmpc_sim_core)
quadmpc_target_defaults(quadmpc_lockstep)
quadmpc_add_tool(quadmpc-lockstep SOURCES main.cpp LIBS quadmpc_lockstep)
