# Ablation ADJ (PAPER.md, Table II): the learned policy choosing among the roadmap nodes around
# the robot within the replan range (graph extractor `adjacent`) instead of the frontiers of
# the path-extended graph, trained by scripts/train-paper (row adj: train.yaml with
# graph_extractor.plugin=adjacent, the shipped model's budget) — the shipped model
# lib/pegnav/models/learned_adj.pt (96 KB, results/training/paper/adj/).
# In kinematic fidelity (base.yaml's, so this file's) the model used to stall: the learned
# policy kept a waypoint the robot had stopped at (decision_interval), deciding every step
# without moving. It now re-decides when the robot has not moved since its last call: 3 of 4
# generated easy maps reached. results/README.md, "The paper's rows: trained models".
extends: learned.yaml
navigator:
  graph_extractor: {plugin: adjacent}
  frontier_policy: {plugin: learned, model: learned_adj}
