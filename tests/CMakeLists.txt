# Test suite. Labels: unit (fast, in-process), integration (several processes or real
# middleware), vm (inside the qemu VM with vcan), sim (closed loop with MuJoCo), slow,
# threading (run again under ThreadSanitizer by the tsan preset).
find_package(GTest REQUIRED)
include(GoogleTest)

# quadmpc_add_gtest(<name> SOURCES ... [LIBS ...] [LABELS ...] [TIMEOUT s])
# One GoogleTest executable; each TEST becomes its own CTest test, discovered when ctest runs.
function(quadmpc_add_gtest name)
  # SERIAL: the tests run alone (closed loops of several processes that must keep real time).
  cmake_parse_arguments(ARG "SERIAL" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} quadmpc_test_support GTest::gtest_main)
  quadmpc_target_defaults(${name})
  gtest_discover_tests(${name}
    DISCOVERY_MODE PRE_TEST
    PROPERTIES TIMEOUT ${ARG_TIMEOUT}
      ENVIRONMENT "QUADMPC_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
      ENVIRONMENT_MODIFICATION
        "CYCLONEDDS_URI=set:file://${PROJECT_SOURCE_DIR}/config/dds/loopback.xml")
  # gtest_discover_tests flattens list values inside PROPERTIES, so a test could carry only one
  # label that way; a script that runs after discovery sets the whole list on each test.
  set(label_script "${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake")
  set(serial "")
  if(ARG_SERIAL)
    set(serial " RUN_SERIAL TRUE")
  endif()
  file(WRITE "${label_script}"
    "foreach(test_name IN LISTS ${name}_TESTS)\n"
    "  set_tests_properties(\"\${test_name}\" PROPERTIES LABELS \"${ARG_LABELS}\"${serial})\n"
    "endforeach()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${label_script}")
  if("threading" IN_LIST ARG_LABELS)
    set_property(GLOBAL APPEND PROPERTY QUADMPC_THREADING_TESTS ${name})
  endif()
endfunction()

add_subdirectory(support)
add_subdirectory(install)
add_subdirectory(dynamics)
add_subdirectory(dynamics/core)
add_subdirectory(solver)
add_subdirectory(can)
add_subdirectory(dds)
add_subdirectory(security)
add_subdirectory(vm)
add_subdirectory(daemon)
add_subdirectory(sim)
add_subdirectory(lockstep)
add_subdirectory(setup)
add_subdirectory(replay)
add_subdirectory(fuzz)

# tools/demo-report: its numbers against a synthetic run, its figures (matplotlib), and the
# report without matplotlib.
# Debian's python3-matplotlib serves /usr/bin/python3 only: a pyenv or venv python3 first on PATH
# (CI machines have one) cannot import it.
find_program(QUADMPC_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT QUADMPC_DEBIAN_PYTHON)
  set(QUADMPC_DEBIAN_PYTHON python3)
endif()
add_test(NAME tools.demo_report
  COMMAND ${QUADMPC_DEBIAN_PYTHON} ${PROJECT_SOURCE_DIR}/tests/tools/demo_report/test_demo_report.py)
set_tests_properties(tools.demo_report PROPERTIES LABELS "unit;demo-report" TIMEOUT 120)

# The benchmark's modes run and print their JSON (a smoke test: nothing here is timed).
add_test(NAME tools.bench_lq_proxddp
  COMMAND $<TARGET_FILE:quadmpc-bench> lq --nx 8 --nu 3 --nc 4 --knots 10 --repeats 2 --method proxddp)
set_tests_properties(tools.bench_lq_proxddp PROPERTIES LABELS "unit"
  PASS_REGULAR_EXPRESSION "\"total_ms\": {\"median\": [0-9.]+")
add_test(NAME tools.bench_gait_proxddp
  COMMAND $<TARGET_FILE:quadmpc-bench> gait --urdf ${PROJECT_SOURCE_DIR}/config/robots/q12/robot.urdf
    --constrained --method proxddp --knots-per-step 5 --repeats 2)
set_tests_properties(tools.bench_gait_proxddp PROPERTIES LABELS "unit"
  PASS_REGULAR_EXPRESSION "\"method\": \"proxddp\",\n  \"constrained\": true")
add_test(NAME tools.bench_lq_parallel_riccati
  COMMAND $<TARGET_FILE:quadmpc-bench> lq --nx 20 --nu 6 --knots 10 --repeats 2 --threads 2
    --parallel-riccati on)
set_tests_properties(tools.bench_lq_parallel_riccati PROPERTIES LABELS "unit"
  PASS_REGULAR_EXPRESSION "\"parallel_riccati\": \"on\",\n  \"repeats\": 2,\n  \"backward_ms\"")
add_test(NAME tools.bench_exchange COMMAND $<TARGET_FILE:quadmpc-bench> exchange --repeats 10)
set_tests_properties(tools.bench_exchange PROPERTIES LABELS "unit"
  PASS_REGULAR_EXPRESSION "\"exchange_us\": [0-9.]+")

# The executables the tsan preset runs: `cmake --build build/tsan --target threading_tests`.
get_property(threading_tests GLOBAL PROPERTY QUADMPC_THREADING_TESTS)
add_custom_target(threading_tests DEPENDS ${threading_tests})
