# The consumer's navigator: installed plugins only, waypoint fidelity (fast).
navigator:
  fidelity: waypoint
  graph_extractor:   {plugin: path_extended}
  frontier_policy:   {plugin: nearest_to_goal}
  motion_controller: {plugin: waypoint}
