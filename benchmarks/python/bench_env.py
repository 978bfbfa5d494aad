"""Wall time per decision of pegnav.Env.step and pegnav.VectorEnv.step, from Python.

One decision = one Env.step: the action handed to the navigator, the simulator run (sensing,
roadmap, controller) up to the next decision of the frontier policy, and the next observation
built as NumPy arrays. The navigator is the training one (examples/configs/train.yaml: waypoint
fidelity); the actions are uniformly random frontiers (the cheapest choice on the Python side,
so the figure is the environment's). Maps: generated dungeons (`--difficulty`), and the
goal-reaching maps of ../shared/maps/goal/train when that folder exists.

    PYTHONPATH=build/python python3 benchmarks/python/bench_env.py [--decisions 3000]
"""
import argparse
import os
import pathlib
import time

import numpy as np

import pegnav

ROOT = pathlib.Path(__file__).resolve().parents[2]
GOAL_MAPS = ROOT.parent / "shared/maps/goal/train"

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--config", default=str(ROOT / "examples/configs/train.yaml"))
parser.add_argument("--decisions", type=int, default=3000, help="decisions per measurement")
parser.add_argument("--vector", type=int, default=os.cpu_count() or 2, help="VectorEnv size")
parser.add_argument("--difficulty", default="medium")
parser.add_argument("--map-limit", type=int, default=200, help="goal maps used (first N)")
args = parser.parse_args()


def measure_env(**where):
    env = pegnav.Env(args.config, seed=0, **where)
    rng = np.random.default_rng(0)
    obs, _ = env.reset()
    spent, cpu, done, episodes = 0.0, 0.0, 0, 0
    while done < args.decisions:
        a = int(rng.integers(len(obs["frontier_indices"])))
        t0, c0 = time.perf_counter(), time.process_time()
        obs, _, terminated, truncated, _ = env.step(a)
        spent += time.perf_counter() - t0
        cpu += time.process_time() - c0  # this process's threads: Python's and the episode's
        done += 1
        if terminated or truncated:
            episodes += 1
            obs, _ = env.reset()  # not timed
    env.close()
    return spent / done, cpu / done, episodes


def measure_alone(**where):
    """The same navigator and episodes with the random policy deciding in C++ (Env.run_policy):
    the simulator's own cost per policy decision, without Python or the handoff."""
    env = pegnav.Env(args.config, seed=0, overrides=["frontier_policy.plugin=random"], **where)
    spent, cpu, done = 0.0, 0.0, 0
    while done < args.decisions:
        t0, c0 = time.perf_counter(), time.process_time()
        info = env.run_policy()  # includes the episode's start (shortest paths on the truth)
        spent += time.perf_counter() - t0
        cpu += time.process_time() - c0
        done += info["decision"]
    return spent / done, cpu / done


def measure_vector(**where):
    n = args.vector
    venv = pegnav.VectorEnv(n, args.config, seed=0, **where)
    rng = np.random.default_rng(0)
    obs, _ = venv.reset()
    steps = max(1, args.decisions // n)
    t0, c0 = time.perf_counter(), time.process_time()
    for _ in range(steps):  # finished environments reset inside step (timed)
        actions = [int(rng.integers(len(o["frontier_indices"]))) for o in obs]
        obs, _, _, _, _ = venv.step(actions)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    venv.close()
    return wall / (steps * n), cpu / (steps * n), n


sources = [(f"generated {args.difficulty}", {"difficulty": args.difficulty})]
if GOAL_MAPS.is_dir():
    files = sorted(GOAL_MAPS.iterdir(), key=lambda p: (len(p.name), p.name))
    files = [str(p) for p in files if p.suffix.lower() in (".png", ".pgm")][: args.map_limit]
    sources.append((f"goal/train (first {len(files)})", {"maps": files}))

cores = os.cpu_count() or 1
print(f"config {pathlib.Path(args.config).name}, {args.decisions} decisions per row, "
      f"{cores} cores, load average {os.getloadavg()[0]:.2f}")
print("Per decision, wall / CPU time (CPU: all threads of the process, i.e. the core-time a "
      "decision costs).")
print("| maps | Env.step | C++ alone (run_policy) | VectorEnv.step (n) | VectorEnv wall x cores | episodes |")
print("|---|---|---|---|---|---|")
ms = lambda x: f"{x * 1e3:.3f}"
for label, where in sources:
    per, per_cpu, episodes = measure_env(**where)
    alone, alone_cpu = measure_alone(**where)
    vper, vcpu, n = measure_vector(**where)
    print(f"| {label} | {ms(per)} / {ms(per_cpu)} ms | {ms(alone)} / {ms(alone_cpu)} ms | "
          f"{ms(vper)} / {ms(vcpu)} ms ({n}) | {ms(vper * min(n, cores))} ms | {episodes} |")
print(f"load average at the end {os.getloadavg()[0]:.2f}")
