cmake_minimum_required(VERSION 3.25)
project(quadmpc VERSION 0.1 LANGUAGES C CXX)

# Whole-body MPC for 12-DoF quadrupeds. One library per top-level part; the daemon and the
# tools link them. Dependencies point one way: daemon -> solver -> dynamics, daemon -> transport.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(QUADMPC_WERROR "Treat compiler warnings as errors" OFF)
option(QUADMPC_NATIVE "Tune for the build machine (-march=native); off for portable binaries" OFF)
option(QUADMPC_BUILD_TESTS "Build the test suite" ON)
option(QUADMPC_BUILD_BENCHMARKS "Build the Google Benchmark suites" ON)
option(QUADMPC_BUILD_SIM "Build the MuJoCo simulator and the MuJoCo cross-checks" ON)
# The fuzz preset: the libFuzzer targets of tests/fuzz instead of the test suite (clang only).
option(QUADMPC_FUZZ "Build the libFuzzer targets (tools/fuzz)" OFF)
# The tsan preset: the solver's parallel regions on std::thread, which ThreadSanitizer can follow
# (solver/src/thread_team.hpp).
option(QUADMPC_TEAM_STD_THREADS "Run the solver's parallel regions on std::thread, not OpenMP" OFF)

find_program(QUADMPC_CCACHE ccache)
if(QUADMPC_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_C_COMPILER_LAUNCHER ${QUADMPC_CCACHE})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${QUADMPC_CCACHE})
endif()

include(GNUInstallDirs)
include(cmake/QuadmpcTargets.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(CycloneDDS REQUIRED)
if(QUADMPC_BUILD_SIM)
  find_package(mujoco REQUIRED)
endif()

add_subdirectory(dynamics)
add_subdirectory(solver)
add_subdirectory(transport)
add_subdirectory(daemon)
add_subdirectory(tools)

if(QUADMPC_FUZZ)
  add_subdirectory(tests/fuzz)
elseif(QUADMPC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

include(cmake/QuadmpcPackage.cmake)
