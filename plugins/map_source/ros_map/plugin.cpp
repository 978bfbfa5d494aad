#include "ros_map/ros_map.hpp"

#include "pegnav/plugin/plugin.hpp"

PEGNAV_PLUGIN(pegnav::map_sources::RosMap);
