name: roadmap_lazy_astar
kind: global_planner
version: 1.0.0
summary: A* on the roadmap with lazy edge checks, the goal once it is seen, a blacklist of stuck waypoints, retreat along the robot's own trajectory.
