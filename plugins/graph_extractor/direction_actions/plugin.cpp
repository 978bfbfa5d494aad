#include "direction_actions/direction_actions.hpp"

#include "pegnav/plugin/plugin.hpp"

PEGNAV_PLUGIN(pegnav::extractors::DirectionActions);
