# The trainer (discrete SAC on navigator rollouts) and the pegnav-train executable behind
# `pegnav train`. LibTorch comes in through pegnav_learned (policies/learned).
if(NOT PEGNAV_WITH_TORCH)
  return()
endif()

pegnav_add_module(train
  SOURCES src/replay.cpp src/sac.cpp src/rollouts.cpp src/mpi_training.cpp src/setup.cpp
          src/subgoal_training.cpp src/trainer.cpp
  PUBLIC_DEPS pegnav::nav pegnav_learned
  PRIVATE_DEPS pegnav::viz pegnav::config pegnav_policy_optimistic fmt::fmt
  INTERNAL)
# `pegnav train --mpi` (src/mpi_training.cpp) when this build has MPI.
if(TARGET pegnav_mpi)
  target_link_libraries(pegnav_train PRIVATE pegnav::mpi)
  target_compile_definitions(pegnav_train PRIVATE PEGNAV_TRAIN_MPI)
endif()

add_executable(pegnav-train src/main.cpp)
target_link_libraries(pegnav-train PRIVATE pegnav::train CLI11::CLI11)
pegnav_warnings(pegnav-train)
install(TARGETS pegnav-train RUNTIME DESTINATION bin)

pegnav_add_tests(train_tests
  SOURCES test/replay_test.cpp test/sac_test.cpp test/trainer_test.cpp
          test/subgoal_training_test.cpp
  DEPS pegnav::train pegnav::mapgen)
if(TARGET train_tests)
  target_compile_definitions(train_tests PRIVATE PEGNAV_PLUGIN_DIR="${PEGNAV_PLUGIN_DIR}")
endif()
