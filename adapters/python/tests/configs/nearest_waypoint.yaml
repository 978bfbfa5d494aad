# The tests' navigator: generated easy dungeons, the fast waypoint fidelity, nearest_to_goal.
navigator:
  fidelity: waypoint
  map_source:        {plugin: dungeon_generator, difficulty: easy}
  graph_extractor:   {plugin: path_extended}
  frontier_policy:   {plugin: nearest_to_goal}
  motion_controller: {plugin: waypoint, replan_steps: 10}
training:
  r_arrival: 20.0
  w_path: -0.1
