"""Drive pegnav.Navigator from a loop of your own: here the simulator's parts (pegnav.sim) stand
in for the robot's scanner driver and motors.

    PYTHONPATH=build/python python3 examples/python/own_simulator.py [--seed 3]
"""
import argparse
import pathlib

import pegnav

ROOT = pathlib.Path(__file__).resolve().parents[2]

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--config", default=str(ROOT / "examples/configs/nearest_to_goal.yaml"))
parser.add_argument("--difficulty", default="easy")
parser.add_argument("--seed", type=int, default=3)
args = parser.parse_args()

nav = pegnav.Navigator(args.config)
p = nav.params
world = pegnav.sim.generate(args.difficulty, args.seed)  # or pegnav.sim.load("map.png")
lidar = pegnav.sim.Lidar(p["lidar_range"], p["lidar_resolution_deg"])

pose = world.start
nav.reset(pose, world.goals, world.extent, world.resolution)
t = 0.0
while True:
    ranges = lidar.scan(world, pose)  # float32, inf where a beam returns nothing
    r = nav.step(pose, ranges, lidar.angle_min, lidar.angle_increment, 0.0, lidar.range_max, t)
    if r.state != "driving":  # "reached", or "failed" with the reason
        break
    if r.next_pose is not None:  # waypoint fidelity: move to the pose
        pose = r.next_pose
    else:  # kinematic: your robot executes (v, w) for one period
        pose = pegnav.sim.integrate(pose, r.v, r.w, r.duration, p["max_speed"],
                                    p["max_turn_rate"], p["robot_radius"])
    t += r.duration
print(f"{world.map_id}: {r.state} ({r.reason}) after {t:.1f} s, {nav.travelled:.1f} m, "
      f"{nav.decisions} decisions")
