"""Evaluate the shipped learned model's actions against pegnav.Env, next to random and nearest
frontier actions chosen in Python, on the same episodes.

The model (policies/learned/model/learned.pt) is LibTorch weights that the `learned` plugin
reads; the Env lets that plugin choose (`env.policy_action()`: the configured policy's choice
at the current decision) and Python executes the choice with `env.step`. The `learned` plugin
is built only with LibTorch: this example needs the release build (`scripts/build`), not the
light one (`cmake --preset light`).

    PYTHONPATH=build/python python3 examples/python/learned_vs_env.py [--episodes 20]
"""
import argparse
import math
import pathlib
import sys

import numpy as np

import pegnav

ROOT = pathlib.Path(__file__).resolve().parents[2]

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--config", default=str(ROOT / "examples/configs/learned.yaml"))
parser.add_argument("--difficulty", default="medium")
parser.add_argument("--episodes", type=int, default=20)
parser.add_argument("--seed", type=int, default=1000)
args = parser.parse_args()

if not any(p["name"] == "learned" for p in pegnav.plugins("frontier_policy")):
    sys.exit("the learned policy plugin is not in this build (it needs LibTorch): build with "
             "scripts/build (the release preset), not the light preset")

env = pegnav.Env(args.config, difficulty=args.difficulty)
rng = np.random.default_rng(0)


def nearest(obs):
    pos, robot, goal = obs["node_positions"], obs["robot_pose"][:2], obs["goal"]
    return int(np.argmin([math.dist(pos[i], robot) + math.dist(goal, pos[i])
                          for i in obs["frontier_indices"]]))


choosers = {
    "learned": lambda obs: env.policy_action(),
    "nearest": nearest,
    "random": lambda obs: int(rng.integers(len(obs["frontier_indices"]))),
}
print(f"{args.episodes} episodes of generated {args.difficulty} maps, seeds {args.seed}...")
agree = asked = 0
for name, choose in choosers.items():
    spl, success, ret = [], [], []
    for k in range(args.episodes):
        obs, info = env.reset(seed=args.seed + k)
        total = 0.0
        while True:
            a = choose(obs)
            if name == "learned":
                agree += a == nearest(obs)
                asked += 1
            obs, reward, terminated, truncated, info = env.step(a)
            total += reward
            if terminated or truncated:
                break
        spl.append(info["spl"])
        success.append(info["success"])
        ret.append(total)
    print(f"{name:8s} SR {np.mean(success):.2f}  SPL {np.mean(spl):.3f}  "
          f"return {np.mean(ret):7.2f}")
print(f"the learned policy chose the nearest frontier at {agree} of {asked} decisions")
env.close()
