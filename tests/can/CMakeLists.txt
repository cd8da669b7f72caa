# Unit tests of quadmpc::can, including the bus conformance suite on the udp:// transport.
quadmpc_add_gtest(can_codec_test SOURCES damiao_mit_codec_test.cpp LIBS quadmpc::can)
quadmpc_add_gtest(can_motor_catalog_test SOURCES motor_catalog_test.cpp LIBS quadmpc::can)
quadmpc_add_gtest(can_candump_test SOURCES candump_log_test.cpp LIBS quadmpc::can)
quadmpc_add_gtest(can_udp_bus_test SOURCES udp_bus_test.cpp bus_conformance.cpp
  LIBS quadmpc::can TIMEOUT 60)
quadmpc_add_gtest(can_motor_table_test SOURCES motor_table_test.cpp LIBS quadmpc::can)
quadmpc_add_gtest(can_motor_emulator_test SOURCES motor_emulator_test.cpp LIBS quadmpc::can)
quadmpc_add_gtest(can_emulator_loop_test SOURCES emulator_loop_test.cpp LIBS quadmpc::can TIMEOUT 60)
quadmpc_add_gtest(can_log_decoder_test SOURCES log_decoder_test.cpp LIBS quadmpc::can)
if(TARGET quadmpc-canlog)
  quadmpc_add_gtest(can_canlog_tool_test SOURCES canlog_tool_test.cpp LIBS quadmpc::can
    TIMEOUT 120)
  target_compile_definitions(can_canlog_tool_test PRIVATE
    QUADMPC_CANLOG="$<TARGET_FILE:quadmpc-canlog>")
  add_dependencies(can_canlog_tool_test quadmpc-canlog)
endif()
quadmpc_add_gtest(can_motor_bus_test SOURCES motor_bus_test.cpp LIBS quadmpc::can)
quadmpc_add_gtest(can_motor_bus_feedback_test SOURCES motor_bus_feedback_test.cpp LIBS quadmpc::can)
quadmpc_add_gtest(can_cubemars_bus_test SOURCES cubemars_bus_test.cpp LIBS quadmpc::can TIMEOUT 60)
