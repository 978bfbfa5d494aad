// The registered half of the learned plugin, the one the registry scans: entry, parameters and
// capabilities, without LibTorch. plugin_backend.cpp (lib/pegnav/backends/pegnav_learned.so) is
// loaded when the first instance is created.
#include "learned/learned_policy.hpp"
#include "pegnav/plugin/backend.hpp"

PEGNAV_PLUGIN_WITH_BACKEND(pegnav::policies::LearnedPolicy);
