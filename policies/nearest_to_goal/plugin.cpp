#include "nearest_to_goal/nearest_to_goal.hpp"

#include "pegnav/plugin/plugin.hpp"

PEGNAV_PLUGIN(pegnav::policies::NearestToGoal);
