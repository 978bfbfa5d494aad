# report.html of `pegnav eval` (used by the cli only, so not installed).
pegnav_add_module(report
  SOURCES src/report.cpp src/thumbnails.cpp
  PUBLIC_DEPS pegnav::nav pegnav::viz
  PRIVATE_DEPS fmt::fmt
  INTERNAL)

pegnav_add_tests(report_tests
  SOURCES test/report_test.cpp
  DEPS pegnav::report fmt::fmt)
if(TARGET report_tests)
  target_compile_definitions(report_tests PRIVATE PEGNAV_PLUGIN_DIR="${PEGNAV_PLUGIN_DIR}")
endif()
