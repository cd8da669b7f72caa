# Recorded CAN traffic replayed into `quadmpcd --replay` (tests/replay/README.md). This binary
# runs directly over udp:// buses with quadmpc-canlog replay (label integration); tests/vm runs
# it again inside the qemu VM on vcan0..3 with canplayer (QUADMPC_REPLAY_TRANSPORT=vcan).
if(TARGET quadmpc-canlog)
  quadmpc_add_gtest(replay_test SOURCES replay_test.cpp
    LIBS quadmpc_daemon_app quadmpc::dynamics yaml-cpp LABELS integration TIMEOUT 240 SERIAL)
  target_compile_definitions(replay_test PRIVATE
    QUADMPCD_PROGRAM="$<TARGET_FILE:quadmpcd>"
    QUADMPC_CANLOG="$<TARGET_FILE:quadmpc-canlog>"
    QUADMPC_REPLAY_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/fixtures")
  add_dependencies(replay_test quadmpcd quadmpc-canlog)
endif()
