# A project outside pegnav's tree, as a third party writes it: it finds the installed package,
# drives the Navigator from its own loop in C++ (pegnav::nav) and in C (pegnav::c), and builds a
# frontier-policy plugin of its own with the installed pegnav_add_plugin, which goal_greedy.yaml
# loads by path. Configure with -DCMAKE_PREFIX_PATH=<pegnav's prefix>.
cmake_minimum_required(VERSION 3.25)
project(pegnav_consumer LANGUAGES C CXX)

find_package(pegnav 1 REQUIRED)

add_executable(navigator_loop navigator_loop.cpp)            # C++: pegnav::Navigator
target_link_libraries(navigator_loop PRIVATE pegnav::nav)

add_executable(c_navigator_loop c_navigator_loop.c)          # C99: <pegnav/pegnav.h>
target_link_libraries(c_navigator_loop PRIVATE pegnav::c m)
set_target_properties(c_navigator_loop PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF)

add_executable(pegnav_consumer compose.cpp)                  # which plugin each block gets
target_link_libraries(pegnav_consumer PRIVATE pegnav::nav)

add_subdirectory(goal_greedy)                                # -> lib/pegnav/plugins/

# The configs next to the built plugin: goal_greedy.yaml names it relative to its own folder.
configure_file(navigator.yaml navigator.yaml COPYONLY)
configure_file(goal_greedy.yaml goal_greedy.yaml COPYONLY)
