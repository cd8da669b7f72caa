# quadmpc::dds — Cyclone DDS topics with ROS 2 wire conventions (issue: transport/dds).
add_subdirectory(idl)
# OpenSSL checks an enclave's certificates and signatures before DDS Security reads them.
find_package(OpenSSL REQUIRED)

quadmpc_add_library(dds
  SOURCES
    src/command_filter.cpp
    src/command_lease.cpp
    src/command_input.cpp
    src/commands.cpp
    src/conversions.cpp
    src/entity.cpp
    src/imu_input.cpp
    src/error.cpp
    src/participant.cpp
    src/qos.cpp
    src/security/enclave_check.cpp
    src/security/settings.cpp
    src/security/xml_scan.cpp
    src/status_writer.cpp
    src/telemetry_writers.cpp
    src/viewer_writers.cpp
    src/waitset.cpp
    $<TARGET_OBJECTS:quadmpc_dds_idl_objects>
  PUBLIC_LIBS CycloneDDS::ddsc
  PRIVATE_LIBS spdlog::spdlog fmt::fmt OpenSSL::Crypto ${CMAKE_DL_LIBS})
add_dependencies(quadmpc_dds quadmpc_dds_idl_generate)
# The generated headers are part of the public interface (messages.hpp includes them).
target_include_directories(quadmpc_dds PUBLIC
  $<BUILD_INTERFACE:${QUADMPC_DDS_GENERATED_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/quadmpc/dds/idl>)

if(QUADMPC_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
