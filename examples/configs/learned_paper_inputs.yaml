# "Ours as published": the learned policy with the paper's node features alone (d, θ, c; no
# planner inputs), trained by scripts/train-paper (row paper_inputs: train.yaml with
# training.planner_inputs=0, the shipped model's budget) — the shipped model
# lib/pegnav/models/learned_paper_inputs.pt (96 KB, results/training/paper/paper_inputs/).
extends: learned.yaml
navigator:
  frontier_policy: {plugin: learned, model: learned_paper_inputs}
