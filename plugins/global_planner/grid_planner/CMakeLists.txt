add_library(pegnav_planner_grid STATIC grid_planner.cpp)
target_include_directories(pegnav_planner_grid PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(pegnav_planner_grid PUBLIC pegnav::core PRIVATE pegnav::world pegnav::sim)
pegnav_warnings(pegnav_planner_grid)
pegnav_add_plugin(SOURCES plugin.cpp DEPS pegnav_planner_grid)

pegnav_add_tests(grid_planner_tests
  SOURCES test/grid_planner_test.cpp
  DEPS pegnav_planner_grid pegnav::world pegnav::sim)
