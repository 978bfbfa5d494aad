# Baseline Graph Pooling (PAPER.md, Table IV): graph-level pooling over the whole roadmap's node
# features, mapped to eight direction actions around the robot (the first towards the goal),
# a direction the roadmap does not reach within the replan range masked — graph extractor
# `direction_actions`, network `graph_pooling: 1` (docs/learned.md). Trained by
# scripts/train-paper (row graph_pooling: train.yaml with the extractor, the network keys and
# the paper's node features, the shipped model's budget) — the shipped model
# lib/pegnav/models/learned_graph_pooling.pt (results/training/paper/graph_pooling/).
extends: learned.yaml
navigator:
  graph_extractor: {plugin: direction_actions}
  frontier_policy: {plugin: learned, model: learned_graph_pooling}
