add_library(pegnav_controller_carrot_dwa STATIC carrot_dwa.cpp)
target_include_directories(pegnav_controller_carrot_dwa PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(pegnav_controller_carrot_dwa PUBLIC pegnav::core PRIVATE pegnav::sim)
pegnav_warnings(pegnav_controller_carrot_dwa)
pegnav_add_plugin(SOURCES plugin.cpp DEPS pegnav_controller_carrot_dwa)

# The tests and benchmark of every control plugin (controllers and classical policies).
include(${CMAKE_CURRENT_SOURCE_DIR}/../control.cmake)
