#include "roadmap_lazy_astar/roadmap_lazy_astar.hpp"

#include "pegnav/plugin/plugin.hpp"

PEGNAV_PLUGIN(pegnav::planning::RoadmapLazyAstar);
