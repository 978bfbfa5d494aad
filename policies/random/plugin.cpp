#include "random/random_policy.hpp"

#include "pegnav/plugin/plugin.hpp"

PEGNAV_PLUGIN(pegnav::policies::RandomPolicy);
