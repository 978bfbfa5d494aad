#include "full_roadmap/full_roadmap.hpp"

#include "pegnav/plugin/plugin.hpp"

PEGNAV_PLUGIN(pegnav::extractors::FullRoadmap);
