#include "trajectory_graph/trajectory_graph.hpp"

#include "pegnav/plugin/plugin.hpp"

PEGNAV_PLUGIN(pegnav::extractors::TrajectoryGraph);
