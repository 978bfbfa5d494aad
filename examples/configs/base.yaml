# The navigator every example shares: the paper's pipeline (path-extended graph, roadmap A*
# with a local planner, replanning every 10 control steps) on a generated complex map.
# Each policy config `extends:` this file and swaps the frontier policy only, so that a
# comparison changes one thing.
navigator:
  fidelity: kinematic
  map_source:        {plugin: dungeon_generator, difficulty: complex}
  graph_extractor:   {plugin: path_extended}
  motion_controller: {plugin: carrot_dwa, replan_steps: 10}
