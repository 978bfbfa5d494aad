# Resolved training configuration of this run (pegnav train)
navigator:
  fidelity: waypoint
  max_steps: 600
  map_source: {plugin: dungeon_generator, difficulty: complex}
  graph_extractor: {plugin: path_extended}
  motion_controller: {plugin: waypoint, replan_steps: 10}
training:
  algorithm: subgoal
  batch_size: 32
  checkpoint_every: 50
  embedding: 32
  encoder_layers: 1
  episodes: 1000
  eval_episodes: 40
  eval_every: 250
  frontier_layers: 1
  gat_layers: 1
  heads: 4
  hops: 7
  lr_actor: 0.001
  max_frontiers: 8
  planner_inputs: 2
  random_choice: 0.2
  replay_capacity: 50000
  threads: 2
  torch_threads: 2
  updates_per_transition: 0.25
  warmup_transitions: 500
# effective training parameters
# episodes: 1000
