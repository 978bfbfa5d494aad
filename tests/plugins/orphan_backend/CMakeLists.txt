pegnav_add_plugin(SOURCES plugin.cpp TEST_ONLY)
