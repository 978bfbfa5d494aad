# A project outside pegnav's tree: finds the installed package, links pegnav::nav and builds one
# plugin with the installed pegnav_add_plugin. tests/install/install_test.sh copies it out of the
# repository and configures it with CMAKE_PREFIX_PATH set to the install prefix only.
cmake_minimum_required(VERSION 3.25)
project(pegnav_consumer_check LANGUAGES CXX)

find_package(pegnav 0.1 REQUIRED)

add_executable(pegnav_consumer main.cpp)
target_link_libraries(pegnav_consumer PRIVATE pegnav::nav)

add_subdirectory(goal_greedy)
