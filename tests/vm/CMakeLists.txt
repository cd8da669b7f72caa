# Tests that need real SocketCAN run inside a qemu VM with vcan0..3 (vm-run, label vm). The VM
# test binary is built like any other, but CTest runs it through vm-run instead of directly.
add_executable(can_vm_test can_vm_test.cpp ../can/bus_conformance.cpp)
target_link_libraries(can_vm_test PRIVATE quadmpc::can quadmpc_test_support GTest::gtest_main)
quadmpc_target_defaults(can_vm_test)

# One boot for the whole binary: the VM takes ~15 s to boot under TCG.
add_test(NAME can_vm.socketcan_and_can_utils
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/vm-run --workdir ${CMAKE_CURRENT_BINARY_DIR}/vm-can
    --timeout 840 -- $<TARGET_FILE:can_vm_test>)
set_tests_properties(can_vm.socketcan_and_can_utils PROPERTIES
  LABELS vm SKIP_RETURN_CODE 77 TIMEOUT 900 RESOURCE_LOCK qemu_vm
  ENVIRONMENT "QUADMPC_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
if(TARGET quadmpc-canlog)
  target_compile_definitions(can_vm_test PRIVATE QUADMPC_CANLOG="$<TARGET_FILE:quadmpc-canlog>")
  add_dependencies(can_vm_test quadmpc-canlog)
endif()

# The harness itself: the command's output and exit code come back out of the VM, and without
# qemu it skips (exit 77) rather than passing or failing silently.
add_test(NAME can_vm.harness_returns_output_and_exit_code
  COMMAND sh -c "out=$(\"$0\" --workdir \"$1\" --timeout 300 -- sh -c 'echo inside-the-vm; ls /sys/class/net | tr \"\\n\" \" \"; exit 3'); rc=$?; echo \"$out\"; [ $rc -eq 3 ] && echo \"$out\" | grep -q inside-the-vm && echo \"$out\" | grep -q vcan3"
    ${CMAKE_CURRENT_SOURCE_DIR}/vm-run ${CMAKE_CURRENT_BINARY_DIR}/vm-harness)
set_tests_properties(can_vm.harness_returns_output_and_exit_code PROPERTIES
  LABELS vm TIMEOUT 400 RESOURCE_LOCK qemu_vm)
add_test(NAME can_vm.harness_skips_without_qemu
  COMMAND sh -c "PATH=/nonexistent /bin/bash \"$0\" --workdir \"$1\" -- true; [ $? -eq 77 ]"
    ${CMAKE_CURRENT_SOURCE_DIR}/vm-run ${CMAKE_CURRENT_BINARY_DIR}/vm-skip)
set_tests_properties(can_vm.harness_skips_without_qemu PROPERTIES LABELS unit TIMEOUT 30)

# The replay fixtures (tests/replay) through real SocketCAN: inside the VM, quadmpcd --replay
# listens on vcan0..3 and canplayer plays each recorded log onto them, with replay clock frames
# (quadmpc-canlog clock) that the daemon ticks on (--replay-clock log). The emulated VM (TCG)
# plays 2 s of log in 5-26 s, unevenly, with stalls of the whole VM; on the log's clock none of
# that changes the outcome. To show it, the test runs beside a busy loop on every core of the
# host (with-cpu-hog) and one inside the VM, and alone (RUN_SERIAL), so that the hogs slow no
# other test.
if(TARGET quadmpc-canlog)  # replay_test is defined in tests/replay, after this directory
  add_test(NAME replay_vm.fixtures_through_vcan_with_canplayer
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/with-cpu-hog --
      ${CMAKE_CURRENT_SOURCE_DIR}/vm-run --workdir ${CMAKE_CURRENT_BINARY_DIR}/vm-replay
      --timeout 840 -- sh -c
      "(while :; do :; done) & hog=$!; \"$0\"; rc=$?; kill $hog; exit $rc"
      $<TARGET_FILE:replay_test>)
  set_tests_properties(replay_vm.fixtures_through_vcan_with_canplayer PROPERTIES
    LABELS vm SKIP_RETURN_CODE 77 TIMEOUT 900 RESOURCE_LOCK qemu_vm RUN_SERIAL TRUE
    ENVIRONMENT "QUADMPC_SOURCE_DIR=${PROJECT_SOURCE_DIR};QUADMPC_REPLAY_TRANSPORT=vcan")
  # A CLOCK_REALTIME jump must change nothing (issue 18, host faults): the trot and the motor
  # timeout replayed while the VM's wall clock jumps an hour ahead and back every 200 ms.
  add_test(NAME replay_vm.realtime_clock_jumps_change_nothing
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/vm-run --workdir ${CMAKE_CURRENT_BINARY_DIR}/vm-clock
      --timeout 600 -- $<TARGET_FILE:replay_test>
      --gtest_filter=Fixtures/Replay.DecodesEstimatesAndReactsAsExpected/motor_timeout_log_clock:Fixtures/Replay.DecodesEstimatesAndReactsAsExpected/trot_log_clock)
  set_tests_properties(replay_vm.realtime_clock_jumps_change_nothing PROPERTIES
    LABELS "vm;faults" SKIP_RETURN_CODE 77 TIMEOUT 700 RESOURCE_LOCK qemu_vm
    ENVIRONMENT "QUADMPC_SOURCE_DIR=${PROJECT_SOURCE_DIR};QUADMPC_REPLAY_TRANSPORT=vcan;QUADMPC_REPLAY_REALTIME_JUMPS=1")
endif()
