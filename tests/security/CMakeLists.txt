# Tests of DDS Security (tools/keys/quadmpc-keys, transport/dds's security and command lease).
# Unit tests run in one process (keystores made by the real quadmpc-keys with openssl);
# integration tests run the status peer, quadmpc-ctl and the daemon as separate processes over
# real Cyclone DDS with the security plugins.
if(NOT TARGET quadmpc_dds)
  return()
endif()

quadmpc_add_gtest(security_unit_tests
  SOURCES
    command_lease_test.cpp
    enclave_check_test.cpp
    keystore_layout_test.cpp
    security_settings_test.cpp
    xml_scan_test.cpp
    support/keystore.cpp
  LIBS quadmpc::dds
  LABELS unit
  TIMEOUT 120)
# xml_scan.hpp is private to transport/dds; its test reaches in.
target_include_directories(security_unit_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
  ${PROJECT_SOURCE_DIR}/transport/dds/src/security)

if(TARGET quadmpc-ctl)
  quadmpc_add_gtest(security_integration_tests
    SOURCES
      secure_commands_test.cpp
      support/keystore.cpp
      ${PROJECT_SOURCE_DIR}/tests/dds/support/child_process.cpp
    LIBS quadmpc::dds
    LABELS integration
    TIMEOUT 180)
  target_include_directories(security_integration_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
    ${PROJECT_SOURCE_DIR}/tests/dds)
  target_compile_definitions(security_integration_tests PRIVATE
    QUADMPC_DDS_STATUS_PEER="$<TARGET_FILE:dds_status_peer>"
    QUADMPC_CTL="$<TARGET_FILE:quadmpc-ctl>")
  add_dependencies(security_integration_tests dds_status_peer quadmpc-ctl)
endif()
