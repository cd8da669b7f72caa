# quadmpc::can — CAN buses (SocketCAN, udp:// development transport), the DaMiao MIT-mode motor
# protocol, the motor table of the robot config, a motor emulator, and candump logs.
quadmpc_add_library(can
  SOURCES
    src/frame.cpp
    src/damiao_mit_codec.cpp
    src/motor_catalog.cpp
    src/candump_log.cpp
    src/can_bus.cpp
    src/socketcan_bus.cpp
    src/udp_bus.cpp
    src/motor_table.cpp
    src/bus_load.cpp
    src/motor_emulator.cpp
    src/log_decoder.cpp
    src/motor_bus.cpp
    src/replay_clock.cpp
  PUBLIC_LIBS
  PRIVATE_LIBS fmt::fmt yaml-cpp)

if(QUADMPC_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
