# Ablation Cluster (PAPER.md, Table II): the learned policy on the path-extended graph with
# frontier clusters (a real member vertex each) in place of the frontier nodes (graph extractor
# `clustered_frontiers`), trained by scripts/train-paper (row cluster: train.yaml with
# graph_extractor.plugin=clustered_frontiers, the shipped model's budget) — the shipped model
# lib/pegnav/models/learned_cluster.pt (96 KB, results/training/paper/cluster/).
extends: learned.yaml
navigator:
  graph_extractor: {plugin: clustered_frontiers}
  frontier_policy: {plugin: learned, model: learned_cluster}
