# The C API (docs/embedding.md): libpegnav_c.so over pegnav::Navigator, header <pegnav/pegnav.h>,
# installed and exported as pegnav::c (pkg-config: pegnav_c). Only the pegnav_* C functions are
# exported from the library; the C++ it is written in stays hidden.
add_library(pegnav_c SHARED src/pegnav_c.cpp)
target_link_libraries(pegnav_c PRIVATE pegnav::nav)
target_compile_definitions(pegnav_c PRIVATE PEGNAV_C_BUILDING)
set_target_properties(pegnav_c PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_link_options(pegnav_c PRIVATE -Wl,--no-undefined)
pegnav_warnings(pegnav_c)
pegnav_export(pegnav_c INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/include)
add_library(pegnav::c ALIAS pegnav_c)

configure_file(pegnav_c.pc.in ${PROJECT_BINARY_DIR}/package/pegnav_c.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/package/pegnav_c.pc DESTINATION ${PEGNAV_INSTALL_LIBDIR}/pkgconfig)

if(PEGNAV_BUILD_TESTS)
  # A C99 program (the .c file is compiled as strict C99, warnings are errors) that drives whole
  # episodes through the C API with the simulator's scans, compares them with pegnav::Navigator
  # driven from C++ on the same episode, and feeds it every kind of bad input. The simulator is
  # C++: test/sim_shim.{h,cpp} wraps the generated map, the LiDAR and the robot for it.
  find_package(Threads REQUIRED)
  add_executable(c_api_test test/c_api_test.c test/sim_shim.cpp)
  target_link_libraries(c_api_test PRIVATE pegnav::c pegnav::nav pegnav::mapgen Threads::Threads)
  set_target_properties(c_api_test PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                        C_EXTENSIONS OFF RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  target_compile_options(c_api_test PRIVATE $<$<COMPILE_LANGUAGE:C>:-Wall -Wextra -pedantic -Werror>
                         $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic>)
  set(_cfg ${CMAKE_CURRENT_SOURCE_DIR}/test)
  add_test(NAME c_api:episodes_reach_the_goal_as_the_cpp_navigator
           COMMAND c_api_test episodes ${_cfg}/kinematic.yaml ${_cfg}/waypoint.yaml)
  add_test(NAME c_api:bad_input_is_refused_with_a_message
           COMMAND c_api_test bad_input ${_cfg}/waypoint.yaml)
  add_test(NAME c_api:messages_reach_the_log_callback
           COMMAND c_api_test log ${_cfg}/kinematic.yaml)
  set_tests_properties(c_api:episodes_reach_the_goal_as_the_cpp_navigator
                       c_api:bad_input_is_refused_with_a_message
                       c_api:messages_reach_the_log_callback
                       PROPERTIES ENVIRONMENT "PEGNAV_PLUGIN_PATH=")
  # The header alone is C99-clean under the strictest flags (no other source hides a problem).
  add_library(pegnav_c_header_check OBJECT test/header_check.c)
  target_link_libraries(pegnav_c_header_check PRIVATE pegnav::c)
  set_target_properties(pegnav_c_header_check PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                        C_EXTENSIONS OFF)
  target_compile_options(pegnav_c_header_check PRIVATE -Wall -Wextra -pedantic -Werror
                         -Wstrict-prototypes -Wmissing-prototypes)
  add_dependencies(c_api_test pegnav_c_header_check)
endif()
