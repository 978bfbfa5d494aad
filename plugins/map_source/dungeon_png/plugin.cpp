#include "dungeon_png/dungeon_png.hpp"

#include "pegnav/plugin/plugin.hpp"

PEGNAV_PLUGIN(pegnav::map_sources::DungeonPng);
