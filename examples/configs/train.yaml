# Training the learned policy: `pegnav train --config examples/configs/train.yaml --out runs/a`.
# Rollouts run the navigator of base.yaml in the fast waypoint fidelity (fixed 0.5 m steps
# along the planned path, sensor update at each step); the frontier policy is the one being
# trained, so none is named here. Maps: the goal-reaching training maps (start and target
# blocks); their last `holdout` files (natural order) are never trained on.
extends: base.yaml
navigator:
  fidelity: waypoint
  max_steps: 600        # 300 m: an untrained policy wanders, and long episodes make big graphs
  motion_controller: {plugin: waypoint, replan_steps: 10}
training:
  maps: ../shared/maps/goal/train
  holdout: 500
  episodes: 4000
  threads: 2
  torch_threads: 2
  batch_size: 32
  updates_per_transition: 0.25
  warmup_transitions: 1000
  eval_every: 250
  eval_episodes: 40
  checkpoint_every: 50
  r_arrival: 10.0
  w_path: -0.05
  shaping: geodesic     # potential-based, from the simulator's truth (docs/learned.md)
  gamma: 0.99
  lr_actor: 0.001
  lr_critic: 0.001
  tau: 0.01
  embedding: 32
  heads: 4
  gat_layers: 1
  encoder_layers: 1
  frontier_layers: 1
  hops: 7
  planner_inputs: 1     # + roadmap distance, optimistic geodesic, excess (docs/learned.md)
