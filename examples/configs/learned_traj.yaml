# Ablation TRAJ (PAPER.md, Table II): the learned policy on the trajectory graph (the robot's
# trajectory nodes joined in time and space, each frontier attached to its nearest trajectory
# node) instead of the path-extended graph, trained by scripts/train-paper (row traj: train.yaml with
# graph_extractor.plugin=trajectory_graph, the shipped model's budget) — the shipped model
# lib/pegnav/models/learned_traj.pt (96 KB, results/training/paper/traj/).
extends: learned.yaml
navigator:
  graph_extractor: {plugin: trajectory_graph}
  frontier_policy: {plugin: learned, model: learned_traj}
