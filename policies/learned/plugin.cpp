#include "learned/learned_policy.hpp"

#include "pegnav/core/plugin.hpp"

PEGNAV_PLUGIN(pegnav::policies::LearnedPolicy);
