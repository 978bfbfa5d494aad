# Training the learned subgoal planner's predictor (docs/subgoal.md):
#   pegnav train --config examples/configs/train_subgoal.yaml --out runs/subgoal
# Supervised, not SAC: the optimistic planner drives (a share `random_choice` of its choices
# replaced by random frontiers, so that states off its own path occur), every decision is
# labelled from the simulator's ground truth, and the predictor learns the labels. The
# periodic evaluation runs the learned_subgoal policy itself on held-back maps. Maps: the
# generator's complex dungeons (a new layout per episode; the validation seeds are never
# trained on), or --maps DIR / training.maps for a folder (its last `holdout` files held back).
extends: base.yaml
navigator:
  fidelity: waypoint
  max_steps: 600
  motion_controller: {plugin: waypoint, replan_steps: 10}
training:
  algorithm: subgoal
  random_choice: 0.2
  max_frontiers: 8
  episodes: 1000        # layouts: one episode per generated map
  threads: 2
  torch_threads: 2
  batch_size: 32
  replay_capacity: 50000
  updates_per_transition: 0.25
  warmup_transitions: 500
  eval_every: 250
  eval_episodes: 40
  checkpoint_every: 50
  lr_actor: 0.001
  embedding: 32
  heads: 4
  gat_layers: 1
  encoder_layers: 1
  frontier_layers: 1
  hops: 7
  planner_inputs: 2     # + planner and layout columns around each node (docs/learned.md)
