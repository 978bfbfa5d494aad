#include "carrot_dwa/carrot_dwa.hpp"

#include "pegnav/core/plugin.hpp"

PEGNAV_PLUGIN(pegnav::control::CarrotDwa);
