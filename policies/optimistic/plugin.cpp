#include "optimistic/optimistic.hpp"

#include "pegnav/plugin/plugin.hpp"

PEGNAV_PLUGIN(pegnav::policies::Optimistic);
