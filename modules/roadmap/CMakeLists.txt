pegnav_add_module(roadmap
  SOURCES src/geometry.cpp src/frontiers.cpp src/planning.cpp src/dstar_lite.cpp
          src/roadmap_builder.cpp
          src/policy_graph.cpp
  PUBLIC_DEPS pegnav::core Boost::graph)

# The extractor plugins' headers are tested here too, on the same hand-built worlds.
pegnav_add_tests(roadmap_tests
  SOURCES test/geometry_test.cpp test/frontiers_test.cpp test/planning_test.cpp
          test/lazy_edges_test.cpp
          test/roadmap_builder_test.cpp test/extractors_test.cpp
  DEPS pegnav::roadmap pegnav::geodesic)
if(TARGET roadmap_tests)
  target_include_directories(roadmap_tests PRIVATE ${PROJECT_SOURCE_DIR}/plugins/graph_extractor)
endif()
