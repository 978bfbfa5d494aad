# The navigator of the ROS node's tests: the paper's pipeline with the greedy frontier policy, in
# kinematic fidelity (the node sends velocities).
navigator:
  fidelity: kinematic
  graph_extractor:   {plugin: path_extended}
  frontier_policy:   {plugin: nearest_to_goal}
  motion_controller: {plugin: carrot_dwa, replan_steps: 10}
