#include "path_extended/path_extended.hpp"

#include "pegnav/plugin/plugin.hpp"

PEGNAV_PLUGIN(pegnav::extractors::PathExtended);
