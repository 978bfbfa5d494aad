# All Google Benchmark suites (*_bench.cpp) build into one executable, build/bin/pegnav_bench.
file(GLOB PEGNAV_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
add_executable(pegnav_bench ${PEGNAV_BENCH_SOURCES})
target_link_libraries(pegnav_bench PRIVATE pegnav::plugin pegnav_policy_nearest_to_goal
                                           benchmark::benchmark benchmark::benchmark_main)
foreach(_m world geodesic sim mapgen roadmap viz nav)
  if(TARGET pegnav_${_m})
    target_link_libraries(pegnav_bench PRIVATE pegnav::${_m})
  endif()
endforeach()
# The rendering and roadmap benchmarks use the tests' fixtures (the demo scene, the worlds).
target_link_libraries(pegnav_bench PRIVATE pegnav_test_support)
pegnav_warnings(pegnav_bench)

# The learned policy's suite links LibTorch, so it is its own executable.
if(PEGNAV_WITH_TORCH)
  add_executable(pegnav_learned_bench learned/learned_bench.cpp)
  target_link_libraries(pegnav_learned_bench PRIVATE pegnav::train pegnav::mapgen pegnav_test_support
                                                     benchmark::benchmark)
  pegnav_warnings(pegnav_learned_bench)
endif()
if(TARGET pegnav_learned_bench)
  target_compile_definitions(pegnav_learned_bench PRIVATE
    PEGNAV_SHIPPED_MODEL="${PROJECT_BINARY_DIR}/lib/pegnav/models/learned.pt"
    PEGNAV_SHIPPED_SUBGOAL_MODEL="${PROJECT_BINARY_DIR}/lib/pegnav/models/learned_subgoal.pt")
endif()
# c_api_bench.cpp: the C API against Navigator::step.
target_link_libraries(pegnav_bench PRIVATE pegnav::c)
