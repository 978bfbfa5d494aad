# The C API tests' navigator in waypoint fidelity (fast: fixed-length steps along the path).
navigator:
  fidelity: waypoint
  graph_extractor:   {plugin: path_extended}
  frontier_policy:   {plugin: utility}
  motion_controller: {plugin: waypoint}
