# Ablation "Ours w/o Replan" (PAPER.md, Table II): the shipped model, but the controller never
# hands the decision back before the chosen frontier is reached (replan_steps: 0 switches the
# paper's replan mechanism off; docs/controllers.md). No model of its own: the paper's row is the
# same network evaluated without replanning.
extends: learned.yaml
navigator:
  motion_controller: {replan_steps: 0}
