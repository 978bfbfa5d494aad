#include "carrot_dwa/carrot_dwa.hpp"

#include "pegnav/plugin/plugin.hpp"

PEGNAV_PLUGIN(pegnav::control::CarrotDwa);
