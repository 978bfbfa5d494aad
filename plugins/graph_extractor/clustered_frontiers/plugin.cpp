#include "clustered_frontiers/clustered_frontiers.hpp"

#include "pegnav/plugin/plugin.hpp"

PEGNAV_PLUGIN(pegnav::extractors::ClusteredFrontiers);
