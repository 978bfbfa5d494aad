# learned_subgoal using only part of its estimates (docs/subgoal.md)
extends: ../../../examples/configs/learned_subgoal.yaml
navigator:
  frontier_policy: {plugin: learned_subgoal, estimates: no_excess, decision_interval: 5.0}
