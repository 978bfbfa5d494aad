#include "waypoint/waypoint.hpp"

#include "pegnav/plugin/plugin.hpp"

PEGNAV_PLUGIN(pegnav::control::Waypoint);
