# The daemon's control and MPC path against the MuJoCo robot on simulated time (tools/lockstep):
# repeatable closed-loop checks, independent of this machine's load.
if(TARGET quadmpc_lockstep)
  quadmpc_add_gtest(lockstep_closed_loop_test SOURCES closed_loop_test.cpp
    LIBS quadmpc_lockstep LABELS integration TIMEOUT 300)
endif()
if(TARGET quadmpc_lockstep)
  quadmpc_add_gtest(lockstep_robots_test SOURCES robots_test.cpp
    LIBS quadmpc_lockstep quadmpc_daemon_app quadmpc_setup LABELS integration TIMEOUT 600)
endif()
if(TARGET quadmpc_lockstep)
  quadmpc_add_gtest(lockstep_gaits_test SOURCES gaits_test.cpp
    LIBS quadmpc_lockstep quadmpc_daemon_app LABELS integration TIMEOUT 300)
endif()
if(TARGET quadmpc_lockstep)
  quadmpc_add_gtest(lockstep_terrain_test SOURCES terrain_test.cpp
    LIBS quadmpc_lockstep quadmpc_daemon_app LABELS integration TIMEOUT 300)
endif()
# The fault campaign's lockstep rows (label faults: daemon/README.md, "Faults").
if(TARGET quadmpc_lockstep)
  quadmpc_add_gtest(lockstep_faults_test SOURCES faults_test.cpp
    LIBS quadmpc_lockstep LABELS "faults;integration" TIMEOUT 300)
endif()
# An hour of simulated gaits, turns and pushes (label soak, outside the default run: tools/soak).
if(TARGET quadmpc_lockstep)
  quadmpc_add_gtest(lockstep_soak_test SOURCES soak_test.cpp
    LIBS quadmpc_lockstep quadmpc_daemon_app LABELS soak TIMEOUT 5400)
endif()
# ProxDDP as the MPC beside Box-FDDP on a slippery floor (issue 16).
if(TARGET quadmpc_lockstep)
  quadmpc_add_gtest(lockstep_proxddp_test SOURCES proxddp_test.cpp
    LIBS quadmpc_lockstep LABELS integration TIMEOUT 600)
endif()
