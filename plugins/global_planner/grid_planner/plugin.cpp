#include "grid_planner/grid_planner.hpp"

#include "pegnav/plugin/plugin.hpp"

PEGNAV_PLUGIN(pegnav::planning::GridPlanner);
