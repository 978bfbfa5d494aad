# Tests and benchmark wiring of the control plugins: the two motion controllers
# (plugins/motion_controller/) and the classical frontier policies utility, optimistic and
# oracle (policies/<name>/). Included once, from carrot_dwa/CMakeLists.txt; targets named
# here that are defined later (the policies) resolve at generate time.

pegnav_add_tests(control_tests
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/test/carrot_dwa_test.cpp
          ${CMAKE_CURRENT_LIST_DIR}/test/waypoint_test.cpp
          ${PROJECT_SOURCE_DIR}/policies/utility/test/utility_test.cpp
          ${PROJECT_SOURCE_DIR}/policies/optimistic/test/optimistic_test.cpp
          ${PROJECT_SOURCE_DIR}/policies/oracle/test/oracle_test.cpp
  DEPS pegnav_controller_carrot_dwa pegnav_controller_waypoint pegnav_policy_utility
       pegnav_policy_nearest_to_goal
       pegnav_policy_optimistic pegnav_policy_oracle pegnav::sim pegnav::world)

# benchmarks/control_bench.cpp needs these libraries; pegnav_bench is created after the
# plugins, so the link is deferred to the end of the top-level CMakeLists.
function(pegnav_control_link_bench)
  if(TARGET pegnav_bench)
    target_link_libraries(pegnav_bench PRIVATE pegnav_controller_carrot_dwa
      pegnav_controller_waypoint pegnav_policy_utility pegnav_policy_optimistic
      pegnav_policy_oracle pegnav::sim pegnav::world)
  endif()
endfunction()
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL pegnav_control_link_bench)
