# The learned frontier policy: the graph network (LibTorch), the plugin and the shipped model.
# Built only with PEGNAV_WITH_TORCH; the trainer (modules/train) links pegnav_learned too.
if(NOT PEGNAV_WITH_TORCH)
  return()
endif()

# Shared, so that the two backends that run it (learned and learned_subgoal) and the trainer
# hold one copy: with a static copy in each backend, a process that loaded both (the plugin
# conformance tests) made LeakSanitizer's tracer crash at every exit.
add_library(pegnav_learned SHARED src/network.cpp src/learned_policy.cpp src/planner_inputs.cpp
                                  src/subgoal_net.cpp src/subgoal_policy.cpp)
set_target_properties(pegnav_learned PROPERTIES VERSION ${PROJECT_VERSION}
                      SOVERSION ${PROJECT_VERSION_MAJOR} INSTALL_RPATH "$ORIGIN")
install(TARGETS pegnav_learned LIBRARY DESTINATION ${PEGNAV_INSTALL_LIBDIR})
target_include_directories(pegnav_learned PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pegnav_learned PUBLIC pegnav::core pegnav::geodesic pegnav::subgoal torch
                                     PRIVATE ${CMAKE_DL_LIBS})
pegnav_warnings(pegnav_learned)

# Two halves (plugin/backend.hpp): the registered plugin (plugin_registered.cpp) has no
# LibTorch, so commands that never create the learned policy do not load it; the backend
# (plugin_backend.cpp) is loaded on first use.
pegnav_add_plugin(SOURCES plugin_backend.cpp DEPS pegnav_learned BACKEND)
set(_backend ${PEGNAV_LAST_PLUGIN})
pegnav_add_plugin(SOURCES plugin_registered.cpp)
target_include_directories(${PEGNAV_LAST_PLUGIN} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_dependencies(${PEGNAV_LAST_PLUGIN} ${_backend})

# The shipped models sit next to the plugin folder: lib/pegnav/models/<name>.pt (the plugin's
# `model` key picks one; learned.pt is the default).
file(GLOB _models CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/model/*.pt)
if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/model/learned.pt)
  message(WARNING "policies/learned/model/learned.pt is missing: the learned plugin has no "
                  "default weights (train one with pegnav train)")
endif()
set(_model_outs "")
foreach(_model IN LISTS _models)
  get_filename_component(_name ${_model} NAME)
  set(_out ${PROJECT_BINARY_DIR}/lib/pegnav/models/${_name})
  add_custom_command(OUTPUT ${_out} COMMAND ${CMAKE_COMMAND} -E copy ${_model} ${_out}
                     DEPENDS ${_model} COMMENT "Shipped model -> lib/pegnav/models/${_name}")
  list(APPEND _model_outs ${_out})
endforeach()
if(_model_outs)
  add_custom_target(pegnav_learned_model ALL DEPENDS ${_model_outs})
  add_dependencies(${PEGNAV_LAST_PLUGIN} pegnav_learned_model)
  install(FILES ${_models} DESTINATION lib/pegnav/models)
endif()

pegnav_add_tests(learned_tests
  SOURCES test/network_test.cpp test/learned_policy_test.cpp test/planner_inputs_test.cpp
          test/subgoal_net_test.cpp
  DEPS pegnav_learned pegnav_policy_optimistic)
