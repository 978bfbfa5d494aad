pegnav_add_plugin(SOURCES plugin.cpp)
