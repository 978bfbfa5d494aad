# Resolved training configuration of this run (pegnav train)
navigator:
  fidelity: waypoint
  max_steps: 600
  map_source: {plugin: dungeon_png}
  graph_extractor: {plugin: local_maps}
  motion_controller: {plugin: waypoint, replan_steps: 10}
training:
  batch_size: 32
  checkpoint_every: 50
  cnn_lstm: 1
  embedding: 32
  encoder_layers: 0
  episodes: 4000
  eval_episodes: 100
  eval_every: 100
  frontier_layers: 0
  gamma: 0.99
  gat_layers: 0
  heads: 4
  holdout: 500
  hops: 7
  lr_actor: 0.001
  lr_alpha: 0
  lr_critic: 0.001
  maps: ../shared/maps/goal/train
  planner_inputs: 0
  r_arrival: 10.0
  shaping: geodesic
  tau: 0.01
  threads: 1
  torch_threads: 1
  updates_per_transition: 0.25
  w_path: -0.05
  warmup_transitions: 1000
# effective training parameters
# episodes: 700
