# The Ipopt cross-check of SolverProxDDP (issue 16): the same constrained problems transcribed
# for Ipopt (test code only: the solver library does not depend on Ipopt). Ipopt comes from
# Debian's coinor-libipopt-dev (tools/install-deps); without it these are skipped.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(IPOPT QUIET IMPORTED_TARGET ipopt)
endif()
if(NOT IPOPT_FOUND)
  message(STATUS "Ipopt not found (pkg-config ipopt; Debian: coinor-libipopt-dev): "
    "the Ipopt cross-check tests and benchmark are skipped")
  return()
endif()

add_library(quadmpc_ipopt_crosscheck STATIC shooting_nlp.cpp ipopt_run.cpp crosscheck.cpp)
target_include_directories(quadmpc_ipopt_crosscheck PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
  ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(quadmpc_ipopt_crosscheck PUBLIC quadmpc::solver PkgConfig::IPOPT)
quadmpc_target_defaults(quadmpc_ipopt_crosscheck)

quadmpc_add_gtest(solver_ipopt_lq_test SOURCES ipopt_lq_test.cpp
  LIBS quadmpc_ipopt_crosscheck)
quadmpc_add_gtest(solver_ipopt_nonlinear_test SOURCES ipopt_nonlinear_test.cpp
  LIBS quadmpc_ipopt_crosscheck)
quadmpc_add_gtest(solver_ipopt_trot_test SOURCES ipopt_trot_test.cpp
  LIBS quadmpc_ipopt_crosscheck)
# Not a test: `quadmpc_ipopt_bench [--repeats N]` prints the two solvers' times as JSON.
# Without the test support's counting operator new (Ipopt allocates much); the robot's URDF is
# found through QUADMPC_SOURCE_DIR, which defaults to this tree.
add_executable(quadmpc_ipopt_bench ipopt_bench.cpp ${PROJECT_SOURCE_DIR}/tests/support/test_paths.cpp)
target_include_directories(quadmpc_ipopt_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_definitions(quadmpc_ipopt_bench PRIVATE
  QUADMPC_DEFAULT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(quadmpc_ipopt_bench PRIVATE quadmpc_ipopt_crosscheck)
quadmpc_target_defaults(quadmpc_ipopt_bench)
quadmpc_add_gtest(solver_ipopt_shooting_nlp_test SOURCES shooting_nlp_test.cpp
  LIBS quadmpc_ipopt_crosscheck)
