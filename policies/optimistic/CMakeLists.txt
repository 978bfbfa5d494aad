# The geodesic cost is the module modules/geodesic (shared with oracle, learned and train).
add_library(pegnav_policy_optimistic INTERFACE)
target_include_directories(pegnav_policy_optimistic INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(pegnav_policy_optimistic INTERFACE pegnav::geodesic)
pegnav_add_plugin(SOURCES plugin.cpp DEPS pegnav_policy_optimistic)
