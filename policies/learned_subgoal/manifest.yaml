name: learned_subgoal
kind: frontier_policy
version: 1.0.0
summary: Learned subgoal planning - a graph predictor of each frontier's success probability and costs, and the expected-cost search over frontier orderings (docs/subgoal.md).
