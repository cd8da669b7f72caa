# The libFuzzer targets (issue 18, "every input fuzzed"). Each target is one source with
# LLVMFuzzerTestOneInput next to the code it fuzzes (<part>/fuzz/), and a seed corpus of small
# files in <part>/fuzz/corpus/<name>/.
#
# - Fuzz preset (QUADMPC_FUZZ, clang-14): fuzz_<name> links libFuzzer's driver; the target
#   `fuzzers` builds them all and fuzzers.txt lists them for tools/fuzz.
# - Test builds: replay_<name> links replay_main.cpp instead, and the test fuzz.<name>.replay
#   (label unit) runs every seed through it, so gcc builds check the corpora and the invariants.

# quadmpc_add_fuzzer(<name> SOURCES ... [LIBS ...] CORPUS <dir> [SEEDS <file>...] [MAX_LEN n]
#                    [DEFINITIONS ...])
# SEEDS: further seed files kept elsewhere in the tree (the shipped configs and URDFs), so the
# seeds follow them as they change. MAX_LEN: libFuzzer's -max_len (default 4096).
function(quadmpc_add_fuzzer name)
  cmake_parse_arguments(ARG "" "CORPUS;MAX_LEN" "SOURCES;LIBS;SEEDS;DEFINITIONS" ${ARGN})
  if(NOT ARG_MAX_LEN)
    set(ARG_MAX_LEN 4096)
  endif()
  if(QUADMPC_FUZZ)
    set(target fuzz_${name})
    add_executable(${target} ${ARG_SOURCES})
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
    add_dependencies(fuzzers ${target})
    string(REPLACE ";" " " seeds "${ARG_SEEDS}")
    file(APPEND ${QUADMPC_FUZZERS_LIST}
      "${name} $<TARGET_FILE:${target}> ${ARG_MAX_LEN} ${ARG_CORPUS} ${seeds}\n")
  else()
    set(target replay_${name})
    add_executable(${target} ${ARG_SOURCES} ${PROJECT_SOURCE_DIR}/tests/fuzz/replay_main.cpp)
    add_test(NAME fuzz.${name}.replay COMMAND ${target} ${ARG_CORPUS} ${ARG_SEEDS})
    set_tests_properties(fuzz.${name}.replay PROPERTIES LABELS unit TIMEOUT 120)
  endif()
  target_link_libraries(${target} PRIVATE ${ARG_LIBS})
  target_compile_definitions(${target} PRIVATE ${ARG_DEFINITIONS})
  quadmpc_target_defaults(${target})
endfunction()

if(QUADMPC_FUZZ)
  add_custom_target(fuzzers)
  # Written at generate time (file(GENERATE)) so that the executables' paths are resolved.
  set(QUADMPC_FUZZERS_LIST ${CMAKE_CURRENT_BINARY_DIR}/fuzzers.txt.in)
  file(WRITE ${QUADMPC_FUZZERS_LIST} "")
endif()

set(can ${PROJECT_SOURCE_DIR}/transport/can/fuzz)
quadmpc_add_fuzzer(candump SOURCES ${can}/fuzz_candump_line.cpp LIBS quadmpc::can
  CORPUS ${can}/corpus/candump MAX_LEN 512)
quadmpc_add_fuzzer(mit SOURCES ${can}/fuzz_mit_frames.cpp LIBS quadmpc::can
  CORPUS ${can}/corpus/mit MAX_LEN 512)

# The config loader, seeded with the shipped configs too; robot.urdf resolves against config/.
file(GLOB shipped_configs ${PROJECT_SOURCE_DIR}/config/*.yaml)
quadmpc_add_fuzzer(daemon_config SOURCES ${PROJECT_SOURCE_DIR}/daemon/fuzz/fuzz_daemon_config.cpp
  LIBS quadmpc_daemon_config CORPUS ${PROJECT_SOURCE_DIR}/daemon/fuzz/corpus/daemon_config
  SEEDS ${shipped_configs} ${PROJECT_SOURCE_DIR}/config/examples/quadmpcd-commented.yaml
  MAX_LEN 16384 DEFINITIONS QUADMPC_FUZZ_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")

# URDF to Model, seeded with the robots' URDFs and the dynamics tests' third-party-style ones.
find_package(console_bridge REQUIRED)
file(GLOB robot_urdfs ${PROJECT_SOURCE_DIR}/config/robots/*/robot.urdf
  ${PROJECT_SOURCE_DIR}/tests/dynamics/fixtures/*.urdf)
quadmpc_add_fuzzer(urdf SOURCES ${PROJECT_SOURCE_DIR}/dynamics/fuzz/fuzz_urdf.cpp
  LIBS quadmpc::dynamics ${console_bridge_LIBRARIES}
  CORPUS ${PROJECT_SOURCE_DIR}/dynamics/fuzz/corpus/urdf SEEDS ${robot_urdfs} MAX_LEN 32768)

# The commands: CommandFilter on decoded samples, and the samples' bytes through Cyclone.
set(dds ${PROJECT_SOURCE_DIR}/transport/dds/fuzz)
quadmpc_add_fuzzer(command_filter SOURCES ${dds}/fuzz_command_filter.cpp LIBS quadmpc::dds
  CORPUS ${dds}/corpus/command_filter MAX_LEN 1024)
quadmpc_add_fuzzer(command_cdr SOURCES ${dds}/fuzz_command_cdr.cpp LIBS quadmpc::dds Eigen3::Eigen
  CORPUS ${dds}/corpus/command_cdr MAX_LEN 1024)

if(QUADMPC_FUZZ)
  file(GENERATE OUTPUT ${PROJECT_BINARY_DIR}/fuzzers.txt INPUT ${QUADMPC_FUZZERS_LIST})
endif()

# Every target for 15 s in every tools/test run (label fuzz): about 2 minutes with the clang
# build in ccache, 2 more without.
if(NOT QUADMPC_FUZZ)
  add_test(NAME fuzz.briefly COMMAND ${PROJECT_SOURCE_DIR}/tools/fuzz 15 ${CMAKE_BINARY_DIR}/fuzz-runs)
  set_tests_properties(fuzz.briefly PROPERTIES LABELS "fuzz" TIMEOUT 900)
endif()
