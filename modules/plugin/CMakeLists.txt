pegnav_add_module(plugin
  SOURCES src/registry.cpp
  PUBLIC_DEPS pegnav::core ${CMAKE_DL_LIBS})

# The registry's tests load the plugins the build produced (conformance, discovery) and the
# broken test plugins (error paths).
pegnav_add_tests(plugin_tests
  SOURCES test/conformance_test.cpp test/registry_errors_test.cpp test/discovery_test.cpp
  DEPS pegnav::plugin)
if(TARGET plugin_tests)
  target_compile_definitions(plugin_tests PRIVATE
    PEGNAV_PLUGIN_DIR="${PEGNAV_PLUGIN_DIR}" PEGNAV_TEST_PLUGIN_DIR="${PEGNAV_TEST_PLUGIN_DIR}")
endif()
