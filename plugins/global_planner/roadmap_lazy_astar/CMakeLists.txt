add_library(pegnav_planner_roadmap_lazy_astar STATIC roadmap_lazy_astar.cpp)
target_include_directories(pegnav_planner_roadmap_lazy_astar PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
# Public: the planner keeps a RoadmapComponents (pegnav/roadmap/planning.hpp) as a member.
target_link_libraries(pegnav_planner_roadmap_lazy_astar PUBLIC pegnav::core pegnav::roadmap
                      PRIVATE pegnav::sim)
pegnav_warnings(pegnav_planner_roadmap_lazy_astar)
pegnav_add_plugin(SOURCES plugin.cpp DEPS pegnav_planner_roadmap_lazy_astar)

pegnav_add_tests(global_planner_tests
  SOURCES test/roadmap_lazy_astar_test.cpp
  DEPS pegnav_planner_roadmap_lazy_astar pegnav::roadmap pegnav::sim)
