# Learned subgoal planning (docs/subgoal.md): a graph predictor estimates for every frontier the
# probability that the goal lies beyond it and the costs of going through or exploring it, and
# the policy starts the ordering of frontiers with the least expected cost. The shipped model
# (lib/pegnav/models/learned_subgoal.pt) was trained by pegnav train with train_subgoal.yaml;
# `--set frontier_policy.weights=runs/subgoal/model.pt` runs another one. Deterministic.
extends: base.yaml
navigator:
  frontier_policy: {plugin: learned_subgoal, max_frontiers: 8}
