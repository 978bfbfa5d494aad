# Ablation ADJ (PAPER.md, Table II): the learned policy choosing among the roadmap nodes around
# the robot within the replan range (graph extractor `adjacent`) instead of the frontiers of
# the path-extended graph, trained by scripts/train-paper (row adj: train.yaml with
# graph_extractor.plugin=adjacent, the shipped model's budget) — the shipped model
# lib/pegnav/models/learned_adj.pt (96 KB, results/training/paper/adj/).
# Known defect: in kinematic fidelity (base.yaml's, so this file's) the model stalls (SR 0 on 4
# generated easy maps, a decision nearly every step, `graph_extractor.range=5` no better); it
# was trained and works in waypoint fidelity (`--set fidelity=waypoint`: generated medium
# map 3 reached, SPL 0.89). results/README.md, "The paper's rows: trained models".
extends: learned.yaml
navigator:
  graph_extractor: {plugin: adjacent}
  frontier_policy: {plugin: learned, model: learned_adj}
