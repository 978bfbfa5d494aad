"""The evaluation and environment rollouts spread over MPI ranks with mpi4py.

Each rank evaluates its share of the episodes with the configured policy deciding in C++
(`Env.run_policy`: `pegnav eval`'s episode, seed `--seed + k` for episode k, episode k on rank
k % size) and steps a `VectorEnv` of its own with random actions (seeds `--seed + 10**6 *
(rank + 1)` onward: no two ranks share an episode); rank 0 gathers both and prints them. The
evaluation's lines are the same for any number of ranks.

    PYTHONPATH=build/python python3 examples/python/mpi_eval.py                 # one rank
    PYTHONPATH=build/python mpirun -n 2 python3 examples/python/mpi_eval.py     # two

(Debian: apt-get install python3-mpi4py openmpi-bin; as root mpirun wants
OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1.)
"""
import argparse
import pathlib
import time

import numpy as np
from mpi4py import MPI

import pegnav

ROOT = pathlib.Path(__file__).resolve().parents[2]

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--config", default=str(ROOT / "examples/configs/nearest_to_goal.yaml"))
parser.add_argument("--difficulty", default="easy")
parser.add_argument("--episodes", type=int, default=6)
parser.add_argument("--seed", type=int, default=0)
parser.add_argument("--envs", type=int, default=2, help="VectorEnv size per rank")
parser.add_argument("--decisions", type=int, default=50, help="VectorEnv steps per rank")
args = parser.parse_args()

comm = MPI.COMM_WORLD
rank, size = comm.Get_rank(), comm.Get_size()

# 1. The evaluation: a fixed share of the episodes per rank.
env = pegnav.Env(args.config, difficulty=args.difficulty)
mine = []
for k in range(rank, args.episodes, size):
    info = env.run_policy(seed=args.seed + k)
    mine.append((k, info["map"], info["status"], info["spl"], info["path_length"]))
env.close()

# 2. Rollouts: a VectorEnv per rank, random actions, GIL released while C++ steps.
rng = np.random.default_rng(rank)
vec = pegnav.VectorEnv(args.envs, args.config, difficulty=args.difficulty,
                       seed=args.seed + 10**6 * (rank + 1))
obs, _ = vec.reset()
start, episodes = time.perf_counter(), 0
for _ in range(args.decisions):
    actions = [int(rng.integers(len(o["frontier_indices"]))) for o in obs]
    obs, rewards, terminated, truncated, infos = vec.step(actions)
    episodes += int(np.sum(terminated | truncated))
rollout = (args.envs * args.decisions, time.perf_counter() - start, episodes)
vec.close()

evaluation = comm.gather(mine, root=0)
rollouts = comm.gather(rollout, root=0)
if rank == 0:
    rows = sorted(r for share in evaluation for r in share)
    for k, map_id, status, spl, path in rows:
        print(f"episode {k}: {map_id} {status} SPL {spl:.4f} path {path:.3f} m")
    print(f"evaluation: {len(rows)} episodes on {size} rank(s), "
          f"SR {np.mean([r[2] == 'reached' for r in rows]):.2f}, "
          f"SPL {np.mean([r[3] for r in rows]):.4f}")
    for r, (steps, seconds, ended) in enumerate(rollouts):
        print(f"rollouts, rank {r}: {steps} decisions in {seconds:.2f} s "
              f"({steps / seconds:.0f}/s), {ended} episodes ended")
