# The learned frontier policy (graph attention, discrete SAC) with the shipped model
# (lib/pegnav/models/learned.pt, trained by pegnav train with train.yaml). Greedy selection;
# `--set frontier_policy.selection=stochastic` samples the actor's distribution instead, and
# `--set frontier_policy.weights=runs/a/model.pt` runs another model.
extends: base.yaml
navigator:
  frontier_policy: {plugin: learned, selection: greedy}
