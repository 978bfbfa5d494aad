// The backend half of the learned plugin: the policy with its network (LibTorch), built into
// lib/pegnav/backends/pegnav_learned.so, which the registry never scans; plugin_registered.cpp
// loads it when the first instance is created.
#include "learned/learned_policy.hpp"

#include "pegnav/plugin/plugin.hpp"

PEGNAV_PLUGIN(pegnav::policies::LearnedPolicy);
