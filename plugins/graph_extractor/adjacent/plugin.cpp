#include "adjacent/adjacent.hpp"

#include "pegnav/plugin/plugin.hpp"

PEGNAV_PLUGIN(pegnav::extractors::Adjacent);
