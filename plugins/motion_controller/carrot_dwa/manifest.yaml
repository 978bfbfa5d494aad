name: carrot_dwa
kind: motion_controller
version: 1.1.0
summary: Kinematic - a carrot on the points it is given, dynamic-window local planner, stuck recovery (was roadmap_astar; the old name is an alias).
