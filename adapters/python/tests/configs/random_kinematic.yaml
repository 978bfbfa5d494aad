# A kinematic navigator (carrot_dwa at 10 Hz) with the random policy.
navigator:
  fidelity: kinematic
  map_source:        {plugin: dungeon_generator, difficulty: easy}
  graph_extractor:   {plugin: path_extended}
  frontier_policy:   {plugin: random}
  motion_controller: {plugin: carrot_dwa, replan_steps: 10}
