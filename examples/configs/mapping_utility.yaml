# Mapping+Utility (PAPER.md, Table V): the utility frontier policy with a dense map for memory:
# every path is a shortest path through the cells the belief map knows free (grid_planner)
# instead of a route on the roadmap; the roadmap only supplies the frontier nodes the policy
# chooses among.
extends: utility.yaml
navigator:
  global_planner: {plugin: grid_planner}
