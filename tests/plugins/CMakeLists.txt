# Test plugins. The well-behaved ones (test_room, test_star, test_centroid, test_straight) are built next to
# the real plugins, flagged `test_only` (`pegnav plugins` lists them with --all), but never
# installed; the broken ones go to lib/pegnav/test_plugins, which nothing scans by default.
add_subdirectory(test_room)
add_subdirectory(test_star)
add_subdirectory(test_centroid)
add_subdirectory(test_straight)
add_subdirectory(throwing_factory)
add_subdirectory(orphan_backend)
add_subdirectory(broken)
# Fault injection (tests/cli/faults_test.sh): plugins that throw, return NaN or an out-of-range
# action, sleep or never arrive, in a folder of their own that only the fault tests scan.
set(PEGNAV_FAULT_PLUGIN_DIR ${PROJECT_BINARY_DIR}/lib/pegnav/fault_plugins)
add_subdirectory(fault_policy)
add_subdirectory(fault_extractor)
add_subdirectory(fault_controller)
