// The backend half of the learned_subgoal plugin: the policy with its predictor (LibTorch).
#include "learned/subgoal_policy.hpp"

#include "pegnav/plugin/plugin.hpp"

PEGNAV_PLUGIN(pegnav::policies::SubgoalPolicy);
