cmake_minimum_required(VERSION 3.25)
project(pegnav VERSION 1.0.0 LANGUAGES C CXX)

option(PEGNAV_WITH_TORCH "Build the learned policy and the trainer (LibTorch)" ON)
option(PEGNAV_BUILD_TESTS "Build the Catch2 test suites" ON)
option(PEGNAV_BUILD_BENCHMARKS "Build pegnav_bench (Google Benchmark)" ON)
option(PEGNAV_WERROR "Treat warnings as errors" OFF)
option(PEGNAV_BUILD_FUZZERS "Build the libFuzzer targets in tests/fuzz (clang only)" OFF)
option(PEGNAV_WITH_PYTHON "Build the Python package pegnav (pybind11; adapters/python)" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()

include(vendor.cmake)
include(cmake/pegnav.cmake)

# Fixtures that the tests and benchmarks of several modules share (headers only).
add_library(pegnav_test_support INTERFACE)
target_include_directories(pegnav_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/tests/support)

if(PEGNAV_BUILD_TESTS)
  enable_testing()
  include(Catch)
  # Catch2 v2's main, compiled once for every test binary.
  add_library(pegnav_test_main STATIC tests/catch_main.cpp)
  target_link_libraries(pegnav_test_main PUBLIC Catch2::Catch2)
  pegnav_warnings(pegnav_test_main)
endif()

# Modules, in dependency order (see README: module graph).
foreach(_m core world geodesic subgoal sim mapgen roadmap viz config plugin nav report mpi train cli)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/modules/${_m}/CMakeLists.txt)
    add_subdirectory(modules/${_m})
  endif()
endforeach()

# Plugins (one folder each; every plugin lands in build/lib/pegnav/plugins).
add_subdirectory(plugins)
add_subdirectory(policies)

# Adapters for other languages (before cmake/install.cmake: they join the package).
add_subdirectory(adapters/c)

if(PEGNAV_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(PEGNAV_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(PEGNAV_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()

# The Python package (docs/python.md), when pybind11 was found (vendor.cmake).
if(PEGNAV_WITH_PYTHON AND pybind11_FOUND)
  add_subdirectory(adapters/python)
endif()
# The ROS node (docs/ros.md), built when Debian's ROS packages are found.
add_subdirectory(adapters/ros)

# Everything that loads plugins at run time depends on all of them being built.
get_property(_plugins GLOBAL PROPERTY PEGNAV_PLUGINS)
foreach(_t pegnav plugin_tests nav_tests pegnav_bench navigator_loop c_navigator_loop c_api_test
           pegnav_python pegnav_ros_node ros_bridge_tests)
  if(TARGET ${_t})
    add_dependencies(${_t} ${_plugins})
  endif()
endforeach()
if(TARGET plugin_tests)
  add_dependencies(plugin_tests pegnav_plugin_throwing_factory pegnav_plugin_orphan_backend
                   pegnav_broken_no_entry
                   pegnav_broken_bad_abi pegnav_broken_bad_layout pegnav_broken_newer_minor)
endif()

# The package (headers, libraries, pegnavConfig.cmake, pegnav.pc), once every library exists.
include(cmake/install.cmake)
