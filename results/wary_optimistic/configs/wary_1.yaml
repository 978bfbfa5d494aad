# The optimistic planner, an assumed-free metre costing 1 more (scripts/eval-wary).
extends: ../../../examples/configs/base.yaml
navigator:
  frontier_policy: {plugin: optimistic, unknown_weight: 1}
