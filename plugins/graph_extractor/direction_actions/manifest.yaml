name: direction_actions
kind: graph_extractor
version: 1.0.0
summary: Graph Pooling baseline input - every roadmap vertex, then eight direction slots around the robot (the first towards the goal); a slot is an action when a roadmap node lies in its sector within the replan range.
