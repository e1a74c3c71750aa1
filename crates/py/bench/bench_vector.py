"""The vector environment against the single-thread simulator (a benchmark script, not a test).

Each round times, one after the other and for ``--seconds`` each:

- ``simulator``: the Rust core stepping one environment in a loop on one thread
  (``VecEnvCore(1).rollout``: no Python per step, no info, no truncation);
- ``vector seq`` / ``vector par``: ``KheperaAvoidVectorEnv(num_envs).step`` called from Python
  with the info dict, the truncations and the autoresets, one thread / split over rayon's;
- ``batch seq``: the Rust core stepping the ``num_envs`` environments in one call on one
  thread (``VecEnvCore(num_envs).rollout``), the vector step's floor;
- ``python loop``: ``EnvCore.step`` called from Python for one environment (info dict
  included), the plain loop the vector env replaces.

Every figure is environment steps per second (one avoidance move and its forward moves), with
uniform random discrete actions drawn beforehand. The ratios are taken within each round and
their median reported, so that a machine loaded by other work moves them less than the rates.
Build the wheel in release first:

    maturin build --release -m crates/py/Cargo.toml -o target/py-wheels && pip install ...
    python crates/py/bench/bench_vector.py [--rounds 7] [--seconds 1] [--num-envs 16]
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
from collections.abc import Callable

import numpy as np

import khepera_rl as k
from khepera_rl import _core

ROWS = 256


def actions(num_envs: int, seed: int = 0) -> np.ndarray:
    return np.random.default_rng(seed).integers(0, 25, size=(ROWS, num_envs), dtype=np.int64)


def timed(step_rows: Callable[[], int], seconds: float) -> float:
    """Env-steps per second of repeated ``step_rows`` calls (each returns its env-steps)."""
    steps, start = 0, time.perf_counter()
    while (elapsed := time.perf_counter() - start) < seconds:
        steps += step_rows()
    return steps / elapsed


def simulator(seconds: float) -> float:
    core = _core.VecEnvCore(1, parallel=False, max_episode_steps=2**32 - 1)
    a = actions(1)
    return timed(lambda: (core.rollout(a), ROWS)[1], seconds)


def batch(num_envs: int, seconds: float) -> float:
    core = _core.VecEnvCore(num_envs, parallel=False, max_episode_steps=2**32 - 1)
    a = actions(num_envs)
    return timed(lambda: (core.rollout(a), ROWS * num_envs)[1], seconds)


def vector(num_envs: int, parallel: bool, seconds: float) -> float:
    envs = k.KheperaAvoidVectorEnv(num_envs=num_envs, parallel=parallel)
    envs.reset(seed=0)
    a = actions(num_envs)

    def rows() -> int:
        for row in a:
            envs.step(row)
        return ROWS * num_envs

    return timed(rows, seconds)


def python_loop(seconds: float) -> float:
    env = _core.EnvCore()
    env.reset(0)
    a = [int(x) for x in actions(1)[:, 0]]

    def rows() -> int:
        for x in a:
            env.step(x)
        return ROWS

    return timed(rows, seconds)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=7)
    parser.add_argument("--seconds", type=float, default=1.0)
    parser.add_argument("--num-envs", type=int, default=16)
    args = parser.parse_args()
    n = args.num_envs
    print(f"khepera_rl {k.__version__}, {os.cpu_count()} logical CPUs, load {os.getloadavg()}")
    runs: dict[str, list[float]] = {}
    for _ in range(args.rounds):
        for name, run in (
            ("simulator", lambda: simulator(args.seconds)),
            ("vector seq", lambda: vector(n, False, args.seconds)),
            ("vector par", lambda: vector(n, True, args.seconds)),
            ("batch seq", lambda: batch(n, args.seconds)),
            ("python loop", lambda: python_loop(args.seconds)),
        ):
            runs.setdefault(name, []).append(run())
    print(f"load after: {os.getloadavg()}")
    for name, rates in runs.items():
        print(f"{name:12} median {statistics.median(rates):10,.0f} env-steps/s"
              f"  (rounds: {', '.join(f'{r:,.0f}' for r in rates)})")
    sim = runs["simulator"]
    for name in ("vector seq", "vector par", "batch seq", "python loop"):
        ratios = [r / s for r, s in zip(runs[name], sim)]
        print(f"{name:12} / simulator: median {statistics.median(ratios):.3f}"
              f"  (rounds: {', '.join(f'{r:.3f}' for r in ratios)})")
    ratios = [p / s for p, s in zip(runs["vector par"], runs["vector seq"])]
    print(f"vector par / vector seq: median {statistics.median(ratios):.3f}")


if __name__ == "__main__":
    main()
