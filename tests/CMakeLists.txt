# Cross-module tests and the plugins they use.
add_subdirectory(plugins)

add_test(NAME cli:exit_codes_and_messages
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_test.sh $<TARGET_FILE:pegnav>
                 ${PROJECT_SOURCE_DIR}/examples/configs)
set_tests_properties(cli:exit_codes_and_messages PROPERTIES ENVIRONMENT "PEGNAV_PLUGIN_PATH=")

# docs/navigator.md's example: compiled, run against the built plugins, and shown verbatim.
add_executable(navigator_loop ${PROJECT_SOURCE_DIR}/examples/navigator/navigator_loop.cpp)
target_link_libraries(navigator_loop PRIVATE pegnav::nav)
set_target_properties(navigator_loop PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
pegnav_warnings(navigator_loop)
add_test(NAME examples:navigator_loop
         COMMAND navigator_loop ${PROJECT_SOURCE_DIR}/examples/configs/utility.yaml)
set_tests_properties(examples:navigator_loop PROPERTIES ENVIRONMENT "PEGNAV_PLUGIN_PATH="
                     PASS_REGULAR_EXPRESSION "goal reached")
add_test(NAME docs:navigator_example_is_shown
         COMMAND ${CMAKE_COMMAND} -DDOC=${PROJECT_SOURCE_DIR}/docs/navigator.md
                 -DSNIPPET=${PROJECT_SOURCE_DIR}/examples/navigator/navigator_loop.cpp
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/docs/contains.cmake)
