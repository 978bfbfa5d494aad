#include "isolated_frontiers/isolated_frontiers.hpp"

#include "pegnav/plugin/plugin.hpp"

PEGNAV_PLUGIN(pegnav::extractors::IsolatedFrontiers);
