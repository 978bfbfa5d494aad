# The same navigator with this project's own policy, loaded by its path (relative to this file).
extends: navigator.yaml
navigator:
  frontier_policy: {plugin: lib/pegnav/plugins/pegnav_goal_greedy.so}
