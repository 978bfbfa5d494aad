pegnav_add_module(core
  SOURCES src/log.cpp src/parallel.cpp src/policy_input.cpp src/progress.cpp
  PUBLIC_DEPS Eigen3::Eigen Boost::graph)

pegnav_add_tests(core_tests
  SOURCES test/concepts_test.cpp test/params_test.cpp test/result_test.cpp test/grid_test.cpp
          test/policy_input_test.cpp test/parallel_test.cpp test/progress_test.cpp
  DEPS pegnav::core)
