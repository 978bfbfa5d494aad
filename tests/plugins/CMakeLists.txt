# Test plugins. The well-behaved ones (test_room, test_star, test_straight) are built next to
# the real plugins, flagged `test_only` (`pegnav plugins` lists them with --all), but never
# installed; the broken ones go to lib/pegnav/test_plugins, which nothing scans by default.
add_subdirectory(test_room)
add_subdirectory(test_star)
add_subdirectory(test_straight)
add_subdirectory(throwing_factory)
add_subdirectory(orphan_backend)
add_subdirectory(broken)
