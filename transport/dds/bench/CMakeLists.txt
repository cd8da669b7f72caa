# Command-to-reception latency over DDS on loopback (a build target, not a test):
#   CYCLONEDDS_URI=file://<repo>/config/dds/loopback.xml \
#     build/<dir>/transport/dds/bench/dds_command_latency_bench
find_package(benchmark REQUIRED)
add_executable(dds_command_latency_bench command_latency_bench.cpp)
target_link_libraries(dds_command_latency_bench PRIVATE quadmpc::dds benchmark::benchmark)
quadmpc_target_defaults(dds_command_latency_bench)
target_compile_definitions(dds_command_latency_bench PRIVATE
  QUADMPC_KEYS_TOOL="${PROJECT_SOURCE_DIR}/tools/keys/quadmpc-keys")
