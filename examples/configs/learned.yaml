# The learned frontier policy (graph attention, discrete SAC) with the shipped model
# (lib/pegnav/models/learned.pt, trained by pegnav train with train.yaml). Greedy selection;
# `--set frontier_policy.selection=stochastic` samples the actor's distribution instead, and
# `--set frontier_policy.weights=runs/a/model.pt` runs another model. decision_interval: the
# policy keeps its waypoint for 5 m, the cadence it was trained at (train.yaml: a decision every
# 10 waypoint steps of 0.5 m), while the controller still replans every 10 control steps.
extends: base.yaml
navigator:
  frontier_policy: {plugin: learned, selection: greedy, decision_interval: 5.0}
