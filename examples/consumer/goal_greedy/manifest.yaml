name: goal_greedy
kind: frontier_policy
version: 0.0.1
summary: Out-of-tree check - the action node nearest to the goal.
