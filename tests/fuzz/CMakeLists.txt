# libFuzzer targets, one per parser an outsider can feed (docs/reliability.md, scripts/fuzz).
# Configured by the `fuzz` preset: clang, with every pegnav library instrumented
# (-fsanitize=fuzzer-no-link,address,undefined); the targets add libFuzzer's main.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "PEGNAV_BUILD_FUZZERS needs clang (libFuzzer): cmake --preset fuzz")
endif()

# The replay buffer alone (it needs no LibTorch): pegnav_train would pull in the navigator.
add_library(pegnav_fuzz_replay STATIC ${PROJECT_SOURCE_DIR}/modules/train/src/replay.cpp)
target_include_directories(pegnav_fuzz_replay PUBLIC ${PROJECT_SOURCE_DIR}/modules/train/include
                                                     ${PROJECT_SOURCE_DIR}/policies/learned)
target_link_libraries(pegnav_fuzz_replay PUBLIC pegnav::core)
pegnav_warnings(pegnav_fuzz_replay)

set(PEGNAV_FUZZERS "")
# pegnav_add_fuzzer(<name> DEPS ...): <name>.cpp -> build-fuzz/fuzz/<name>.
function(pegnav_add_fuzzer name)
  cmake_parse_arguments(F "" "" "DEPS" ${ARGN})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${F_DEPS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
  pegnav_warnings(${name})
  set(PEGNAV_FUZZERS ${PEGNAV_FUZZERS} ${name} PARENT_SCOPE)
endfunction()

pegnav_add_fuzzer(fuzz_dungeon_png DEPS pegnav::world)
pegnav_add_fuzzer(fuzz_pgm DEPS pegnav::world)
pegnav_add_fuzzer(fuzz_ros_map DEPS pegnav::world)
pegnav_add_fuzzer(fuzz_navigator_config DEPS pegnav::config)
# No target for the learned policy's weights file: LibTorch 1.13's headers do not compile
# with clang 14 in C++20 mode (docs/reliability.md, Fuzzing), so the fuzz preset builds no
# LibTorch at all.
pegnav_add_fuzzer(fuzz_replay DEPS pegnav_fuzz_replay)
pegnav_add_fuzzer(fuzz_episodes_csv DEPS pegnav::nav)
# The C API's step inputs: the navigator it creates loads these plugins at run time.
pegnav_add_fuzzer(fuzz_c_api_step DEPS pegnav::c)
# clang links the sanitizer runtimes into executables only: a shared library instrumented with
# them has undefined references until the fuzzer loads it, so the --no-undefined of pegnav_c
# and of the plugins (cmake/pegnav_plugin.cmake; their only link option) goes in this build.
get_property(_plugins GLOBAL PROPERTY PEGNAV_PLUGINS)
set_property(TARGET pegnav_c ${_plugins} PROPERTY LINK_OPTIONS "")
add_dependencies(fuzz_c_api_step pegnav_plugin_dungeon_generator pegnav_plugin_path_extended
                 pegnav_plugin_nearest_to_goal pegnav_plugin_waypoint
                 pegnav_plugin_roadmap_lazy_astar)

# The seed corpora (scripts/fuzz runs it before the fuzzers).
add_executable(pegnav_fuzz_seeds make_seeds.cpp)
target_link_libraries(pegnav_fuzz_seeds PRIVATE pegnav::world pegnav::nav pegnav_fuzz_replay)
# tests/support/random_graphs.hpp: the policy graphs of the learned policy's tests (torch-free).
target_include_directories(pegnav_fuzz_seeds PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
set_target_properties(pegnav_fuzz_seeds PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
pegnav_warnings(pegnav_fuzz_seeds)
list(APPEND PEGNAV_FUZZERS pegnav_fuzz_seeds)
add_custom_target(pegnav_fuzzers DEPENDS ${PEGNAV_FUZZERS})
