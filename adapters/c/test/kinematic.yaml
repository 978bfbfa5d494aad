# The C API tests' navigator in kinematic fidelity: (v, w) for every control period.
navigator:
  fidelity: kinematic
  graph_extractor:   {plugin: path_extended}
  frontier_policy:   {plugin: utility}
  motion_controller: {plugin: carrot_dwa}
