pegnav_add_module(nav
  SOURCES src/compose.cpp src/navigator.cpp src/episode.cpp src/episode_io.cpp
          src/csv.cpp src/episodes_csv.cpp src/eval.cpp src/eval_run.cpp src/files.cpp src/reward.cpp
  PUBLIC_DEPS pegnav::config pegnav::plugin pegnav::world pegnav::sim pegnav::roadmap
  PRIVATE_DEPS fmt::fmt nlohmann_json::nlohmann_json)

pegnav_add_tests(nav_tests
  SOURCES test/compose_test.cpp test/navigator_test.cpp test/episode_test.cpp test/eval_test.cpp
  DEPS pegnav::nav pegnav::mapgen fmt::fmt)
if(TARGET nav_tests)
  target_compile_definitions(nav_tests PRIVATE PEGNAV_PLUGIN_DIR="${PEGNAV_PLUGIN_DIR}")
endif()
