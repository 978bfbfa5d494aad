#include "utility/utility.hpp"

#include "pegnav/plugin/plugin.hpp"

PEGNAV_PLUGIN(pegnav::policies::Utility);
