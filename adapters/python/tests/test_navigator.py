"""pegnav.Navigator driven by a loop of the test's own, from the simulator's parts (pegnav.sim)."""
import math

import numpy as np
import pytest

import pegnav


def drive(nav, world, lidar, seed, max_steps=20000):
    """Scan, step, move - what a robot does; collisions leave the robot where it was."""
    pose = world.start
    nav.reset(pose, world.goals, world.extent, world.resolution, seed=seed)
    p = nav.params
    t = 0.0
    for _ in range(max_steps):
        ranges = lidar.scan(world, pose)
        r = nav.step(pose, ranges, lidar.angle_min, lidar.angle_increment, 0.0, lidar.range_max, t)
        assert r.path.dtype == np.float64 and (r.path.size == 0 or r.path.shape[1] == 2)
        if r.state != "driving":
            return r
        if r.next_pose is not None:
            nxt = r.next_pose
        else:
            nxt = pegnav.sim.integrate(pose, r.v, r.w, p["control_period"], p["max_speed"],
                                       p["max_turn_rate"], p["robot_radius"])
        if not world.sweep_collides(pose[:2], nxt[:2], p["robot_radius"]):
            pose = nxt
        else:
            pose = (pose[0], pose[1], nxt[2])
        t += r.duration
    raise AssertionError("no end")


@pytest.mark.parametrize("config", ["nearest_config", "kinematic_config"])
def test_own_loop_drives_the_navigator_to_the_goal(config, request):
    path = request.getfixturevalue(config)
    nav = pegnav.Navigator(path)
    for seed in (1, 3):
        world = pegnav.sim.generate("easy", seed)
        assert world.grid.dtype == np.uint8 and world.grid.ndim == 2
        lidar = pegnav.sim.Lidar(nav.params["lidar_range"], nav.params["lidar_resolution_deg"])
        r = drive(nav, world, lidar, seed)
        assert r.state == "reached", r.reason
        g = r.graph
        assert {"node_features", "edge_index", "robot_index", "frontier_indices"} <= set(g)
        assert nav.decisions > 0
        assert math.dist(world.goals[0], nav.path[-1] if len(nav.path) else world.goals[0]) < 5


def test_own_loop_matches_the_simulator_episode(nearest_config):
    # The same navigator, map and seed through Env (the simulator's loop, the plugin choosing)
    # and through the test's own loop: the same path, to the last bit.
    env = pegnav.Env(nearest_config, difficulty="easy")
    env.reset(seed=2)
    while True:
        _, _, terminated, truncated, info = env.step(env.policy_action())
        if terminated or truncated:
            break
    nav = pegnav.Navigator(nearest_config)
    world = pegnav.sim.generate("easy", 2)
    lidar = pegnav.sim.Lidar(nav.params["lidar_range"], nav.params["lidar_resolution_deg"])
    r = drive(nav, world, lidar, 2)
    assert r.state == "reached" and info["success"]
    assert nav.travelled == pytest.approx(info["path_length"], rel=1e-12)
