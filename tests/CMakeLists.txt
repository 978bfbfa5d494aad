# Cross-module tests and the plugins they use.
add_subdirectory(plugins)

add_test(NAME cli:exit_codes_and_messages
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_test.sh $<TARGET_FILE:pegnav>
                 ${PROJECT_SOURCE_DIR}/examples/configs)
set_tests_properties(cli:exit_codes_and_messages PROPERTIES ENVIRONMENT "PEGNAV_PLUGIN_PATH=")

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
