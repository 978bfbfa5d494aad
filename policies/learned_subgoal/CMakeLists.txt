# Learned subgoal planning (docs/subgoal.md): the predictor and the policy live in
# policies/learned (pegnav_learned); this folder makes them the plugin `learned_subgoal`, in two
# halves like `learned` (the registered one without LibTorch, the backend loaded on first use).
# Its shipped model is policies/learned/model/learned_subgoal.pt.
if(NOT PEGNAV_WITH_TORCH)
  return()
endif()
pegnav_add_plugin(SOURCES plugin_backend.cpp DEPS pegnav_learned BACKEND)
set(_backend ${PEGNAV_LAST_PLUGIN})
pegnav_add_plugin(SOURCES plugin_registered.cpp)
target_include_directories(${PEGNAV_LAST_PLUGIN} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../learned)
add_dependencies(${PEGNAV_LAST_PLUGIN} ${_backend})
if(TARGET pegnav_learned_model)
  add_dependencies(${PEGNAV_LAST_PLUGIN} pegnav_learned_model)
endif()
