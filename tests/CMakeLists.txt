# Cross-module tests and the plugins they use.
add_subdirectory(plugins)

add_test(NAME cli:exit_codes_and_messages
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_test.sh $<TARGET_FILE:pegnav>
                 ${PROJECT_SOURCE_DIR}/examples/configs)
set_tests_properties(cli:exit_codes_and_messages PROPERTIES ENVIRONMENT "PEGNAV_PLUGIN_PATH=")
add_test(NAME cli:config_all_round_trip
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/config_all_test.sh $<TARGET_FILE:pegnav>)
set_tests_properties(cli:config_all_round_trip PROPERTIES ENVIRONMENT "PEGNAV_PLUGIN_PATH=")
add_test(NAME cli:quiet_and_verbose
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/logging_test.sh $<TARGET_FILE:pegnav>)
set_tests_properties(cli:quiet_and_verbose PROPERTIES ENVIRONMENT "PEGNAV_PLUGIN_PATH=")

# The installed package: install into a temporary prefix, run the installed CLI there and after
# moving the prefix, and build a project outside the tree against it (find_package, pkg-config,
# an out-of-tree plugin: examples/consumer, in C++ and C). Needs the whole build; the consumer
# project builds with -j2.
add_test(NAME install:package_and_consumer
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh ${CMAKE_COMMAND}
                 ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}/examples/consumer
                 ${PEGNAV_WITH_TORCH} "$<$<TARGET_EXISTS:pegnav_python>:${Python_EXECUTABLE}>")
set_tests_properties(install:package_and_consumer PROPERTIES
  ENVIRONMENT "PEGNAV_PLUGIN_PATH=" TIMEOUT 1500 PROCESSORS 2)

# Fault injection (the fault_* test plugins) and eval --resume after SIGKILL at random moments.
add_test(NAME cli:faults COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/faults_test.sh $<TARGET_FILE:pegnav>)
add_test(NAME cli:resume_after_kill
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/resume_test.sh $<TARGET_FILE:pegnav>)
set_tests_properties(cli:faults cli:resume_after_kill PROPERTIES ENVIRONMENT "PEGNAV_PLUGIN_PATH=")
# report.html rendered by a real browser (Debian's chromium; scripts/deps installs it).
find_program(PEGNAV_CHROMIUM NAMES chromium chromium-browser)
if(PEGNAV_CHROMIUM)
  add_test(NAME cli:report_renders_in_chromium
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/report_chromium_test.sh $<TARGET_FILE:pegnav>
                   ${PEGNAV_CHROMIUM})
  set_tests_properties(cli:report_renders_in_chromium PROPERTIES ENVIRONMENT "PEGNAV_PLUGIN_PATH=")
else()
  message(STATUS "pegnav: chromium not found, the report's browser test is not registered. "
                 "Install it with: apt-get install chromium (or run scripts/deps)")
endif()
# pegnav eval --mpi under a real mpirun (Open MPI, shared memory on this machine).
if(TARGET pegnav_mpi AND PEGNAV_MPIRUN)
  add_test(NAME cli:eval_mpi
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/mpi_eval_test.sh $<TARGET_FILE:pegnav>
                   ${PEGNAV_MPIRUN})
  set_tests_properties(cli:eval_mpi PROPERTIES
    ENVIRONMENT "PEGNAV_PLUGIN_PATH=" PROCESSORS 2 TIMEOUT 900)
endif()
# pegnav train --mpi under a real mpirun (the trainer needs the LibTorch build).
if(TARGET pegnav_mpi AND TARGET pegnav-train AND PEGNAV_MPIRUN)
  add_test(NAME cli:train_mpi
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/mpi_train_test.sh $<TARGET_FILE:pegnav>
                   ${PEGNAV_MPIRUN})
  set_tests_properties(cli:train_mpi PROPERTIES
    ENVIRONMENT "PEGNAV_PLUGIN_PATH=" PROCESSORS 2 TIMEOUT 1800)
endif()
# scripts/reproduce-paper --quick (the learned rows need the LibTorch build).
if(TARGET pegnav-train)
  add_test(NAME scripts:reproduce_paper_quick
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/reproduce_paper_test.sh $<TARGET_FILE:pegnav>
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties(scripts:reproduce_paper_quick PROPERTIES
    ENVIRONMENT "PEGNAV_PLUGIN_PATH=" PROCESSORS 2 TIMEOUT 1800)
endif()
if(TARGET pegnav-train)
  add_test(NAME cli:train_resume_after_kill
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/train_kill_test.sh $<TARGET_FILE:pegnav-train>)
  set_tests_properties(cli:train_resume_after_kill PROPERTIES ENVIRONMENT "PEGNAV_PLUGIN_PATH=")
endif()
# The Navigator loops of examples/consumer (C++ and C), built here too: compiled, run against the
# built plugins, and shown verbatim by docs/navigator.md and docs/embedding.md.
add_executable(navigator_loop ${PROJECT_SOURCE_DIR}/examples/consumer/navigator_loop.cpp)
target_link_libraries(navigator_loop PRIVATE pegnav::nav)
set_target_properties(navigator_loop PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
pegnav_warnings(navigator_loop)
add_executable(c_navigator_loop ${PROJECT_SOURCE_DIR}/examples/consumer/c_navigator_loop.c)
target_link_libraries(c_navigator_loop PRIVATE pegnav::c m)
set_target_properties(c_navigator_loop PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin
                      C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(c_navigator_loop PRIVATE -Wall -Wextra -pedantic -Werror)
add_test(NAME examples:navigator_loop
         COMMAND navigator_loop ${PROJECT_SOURCE_DIR}/examples/configs/utility.yaml)
add_test(NAME examples:c_navigator_loop_kinematic
         COMMAND c_navigator_loop ${PROJECT_SOURCE_DIR}/examples/configs/utility.yaml)
add_test(NAME examples:c_navigator_loop_waypoint
         COMMAND c_navigator_loop ${PROJECT_SOURCE_DIR}/examples/consumer/navigator.yaml)
set_tests_properties(examples:navigator_loop examples:c_navigator_loop_kinematic
                     examples:c_navigator_loop_waypoint PROPERTIES
                     ENVIRONMENT "PEGNAV_PLUGIN_PATH=" PASS_REGULAR_EXPRESSION "goal reached")
foreach(_doc_snippet
    "navigator.md;examples/consumer/navigator_loop.cpp"
    "embedding.md;examples/consumer/navigator_loop.cpp"
    "embedding.md;examples/consumer/c_navigator_loop.c"
    "embedding.md;examples/consumer/CMakeLists.txt"
    "embedding.md;examples/consumer/navigator.yaml"
    "embedding.md;examples/consumer/goal_greedy.yaml"
    "embedding.md;examples/consumer/goal_greedy/manifest.yaml"
    "embedding.md;examples/consumer/goal_greedy/CMakeLists.txt"
    "embedding.md;examples/consumer/goal_greedy/plugin.cpp")
  list(GET _doc_snippet 0 _doc)
  list(GET _doc_snippet 1 _snippet)
  string(REGEX REPLACE "[/.]" "_" _name "${_snippet}")
  string(REGEX REPLACE "\\.md$" "" _doc_name "${_doc}")
  add_test(NAME docs:${_doc_name}_shows_${_name}
           COMMAND ${CMAKE_COMMAND} -DDOC=${PROJECT_SOURCE_DIR}/docs/${_doc}
                   -DSNIPPET=${PROJECT_SOURCE_DIR}/${_snippet}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/docs/contains.cmake)
endforeach()
