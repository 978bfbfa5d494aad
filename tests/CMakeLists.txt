# Cross-module tests and the plugins they use.
add_subdirectory(plugins)

add_test(NAME cli:exit_codes_and_messages
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_test.sh $<TARGET_FILE:pegnav>
                 ${PROJECT_SOURCE_DIR}/examples/configs)
set_tests_properties(cli:exit_codes_and_messages PROPERTIES ENVIRONMENT "PEGNAV_PLUGIN_PATH=")

# The installed package: install into a temporary prefix, run the installed CLI there and after
# moving the prefix, and build a project outside the tree against it (find_package, pkg-config,
# an out-of-tree plugin). Needs the whole build; the consumer project builds with -j2.
add_test(NAME install:package_and_consumer
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh ${CMAKE_COMMAND}
                 ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/install/consumer
                 ${PEGNAV_WITH_TORCH} "$<$<TARGET_EXISTS:pegnav_python>:${Python_EXECUTABLE}>")
set_tests_properties(install:package_and_consumer PROPERTIES
  ENVIRONMENT "PEGNAV_PLUGIN_PATH=" TIMEOUT 1500 PROCESSORS 2)

# Fault injection (the fault_* test plugins) and eval --resume after SIGKILL at random moments.
add_test(NAME cli:faults COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/faults_test.sh $<TARGET_FILE:pegnav>)
add_test(NAME cli:resume_after_kill
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/resume_test.sh $<TARGET_FILE:pegnav>)
set_tests_properties(cli:faults cli:resume_after_kill PROPERTIES ENVIRONMENT "PEGNAV_PLUGIN_PATH=")
if(TARGET pegnav-train)
  add_test(NAME cli:train_resume_after_kill
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/train_kill_test.sh $<TARGET_FILE:pegnav-train>)
  set_tests_properties(cli:train_resume_after_kill PROPERTIES ENVIRONMENT "PEGNAV_PLUGIN_PATH=")
endif()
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
