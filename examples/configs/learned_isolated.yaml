# Ablation Isolated (PAPER.md, Table II): the learned policy on the robot node and the frontier
# nodes alone, without edges or path nodes (graph extractor `isolated_frontiers`), trained by
# scripts/train-paper (row isolated: train.yaml with graph_extractor.plugin=isolated_frontiers,
# the shipped model's budget) — the shipped model lib/pegnav/models/learned_isolated.pt
# (96 KB, results/training/paper/isolated/).
extends: learned.yaml
navigator:
  graph_extractor: {plugin: isolated_frontiers}
  frontier_policy: {plugin: learned, model: learned_isolated}
