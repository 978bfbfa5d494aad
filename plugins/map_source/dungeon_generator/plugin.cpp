#include "dungeon_generator/dungeon_generator.hpp"

#include "pegnav/plugin/plugin.hpp"

PEGNAV_PLUGIN(pegnav::map_sources::DungeonGenerator);
