add_library(pegnav_policy_oracle INTERFACE)
target_include_directories(pegnav_policy_oracle INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(pegnav_policy_oracle INTERFACE pegnav::geodesic)
pegnav_add_plugin(SOURCES plugin.cpp DEPS pegnav_policy_oracle)
