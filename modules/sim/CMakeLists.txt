pegnav_add_module(sim
  SOURCES src/lidar.cpp src/integrate.cpp src/robot.cpp src/crowd.cpp
  PUBLIC_DEPS pegnav::core)

pegnav_add_tests(sim_tests
  SOURCES test/lidar_test.cpp test/integrate_test.cpp test/window_test.cpp
          test/robot_test.cpp test/collision_test.cpp test/crowd_test.cpp
          test/equivalence_test.cpp
  DEPS pegnav::sim pegnav::mapgen)
