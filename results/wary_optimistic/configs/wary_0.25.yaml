# The optimistic planner, an assumed-free metre costing 0.25 more (scripts/eval-wary).
extends: ../../../examples/configs/base.yaml
navigator:
  frontier_policy: {plugin: optimistic, unknown_weight: 0.25}
