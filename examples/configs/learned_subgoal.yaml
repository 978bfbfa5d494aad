# Learned subgoal planning (docs/subgoal.md): a graph predictor estimates for every frontier the
# probability that the goal lies beyond it and the costs of going through or exploring it, and
# the policy starts the ordering of frontiers with the least expected cost. The shipped model
# (lib/pegnav/models/learned_subgoal.pt) was trained by pegnav train with train_subgoal.yaml;
# `--set frontier_policy.weights=runs/subgoal/model.pt` runs another one. Deterministic.
# decision_interval: the policy keeps its waypoint for 5 m, the cadence its training evaluated it
# at (a decision every 10 waypoint steps of 0.5 m), as learned.yaml does; the controller still
# replans every 10 control steps.
extends: base.yaml
navigator:
  frontier_policy: {plugin: learned_subgoal, max_frontiers: 8, decision_interval: 5.0}
