# Ablation PointNet (PAPER.md, Table III, Ours-PointNet): the learned policy with a PointNet
# graph-level feature (a per-node MLP max-pooled over the graph, joined to every node's
# embedding) in place of the graph attention, on the path-extended graph; trained by
# scripts/train-paper (row pointnet: train.yaml with training.pointnet=1, gat_layers=0,
# encoder_layers=0, the shipped model's budget) — the shipped model
# lib/pegnav/models/learned_pointnet.pt (results/training/paper/pointnet/). The network is read
# from the weights file, so nothing else changes here.
extends: learned.yaml
navigator:
  frontier_policy: {plugin: learned, model: learned_pointnet}
