# Test plugins. The well-behaved ones (test_room, test_star, test_straight) are installed with
# the real plugins, flagged `test_only`, so that every kind has a plugin until the real ones
# arrive; the broken ones go to lib/pegnav/test_plugins, which nothing scans by default.
add_subdirectory(test_room)
add_subdirectory(test_star)
add_subdirectory(test_centroid)
add_subdirectory(test_straight)
add_subdirectory(throwing_factory)
add_subdirectory(orphan_backend)
add_subdirectory(broken)
