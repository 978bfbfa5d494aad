"""Random actions in pegnav.Env: one step per decision of the frontier policy.

    PYTHONPATH=build/python python3 examples/python/random_env.py [--episodes 5]
"""
import argparse
import pathlib

import numpy as np

import pegnav

ROOT = pathlib.Path(__file__).resolve().parents[2]

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--config", default=str(ROOT / "examples/configs/train.yaml"))
parser.add_argument("--difficulty", default="medium", help="generated maps (easy, medium, complex)")
parser.add_argument("--episodes", type=int, default=5)
args = parser.parse_args()

env = pegnav.Env(args.config, difficulty=args.difficulty, seed=0)
rng = np.random.default_rng(0)
for episode in range(args.episodes):
    obs, info = env.reset()
    total, decisions = 0.0, 0
    while True:
        action = int(rng.integers(len(obs["frontier_indices"])))  # an index into the frontiers
        obs, reward, terminated, truncated, info = env.step(action)
        total += reward
        decisions += 1
        if terminated or truncated:
            break
    print(f"{info['map']}: {info['status']} after {decisions} decisions, "
          f"return {total:.2f}, path {info['path_length']:.1f} m "
          f"(shortest {info['shortest_length']:.1f} m), SPL {info['spl']:.3f}")
env.close()
