// The registered half of the learned_subgoal plugin: entry, parameters and capabilities,
// without LibTorch; plugin_backend.cpp (lib/pegnav/backends/pegnav_learned_subgoal.so) is
// loaded when the first instance is created.
#include "learned/subgoal_policy.hpp"
#include "pegnav/plugin/backend.hpp"

PEGNAV_PLUGIN_WITH_BACKEND(pegnav::policies::SubgoalPolicy);
