name: grid_planner
kind: global_planner
version: 1.0.0
summary: Shortest paths through the cells the dense belief map knows free, at the robot's clearance (the Mapping+Utility baseline of the paper's Table V); a blacklist of waypoints it could not reach or got stuck on, retreat along the robot's own trajectory.
