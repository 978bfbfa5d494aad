name: roadmap_lazy_astar
kind: global_planner
version: 1.0.0
summary: Shortest paths on the roadmap (D* Lite, repaired between decisions) with lazy edge checks, the goal once it is seen, a blacklist of stuck waypoints, retreat along the robot's own trajectory.
