"""What one vector step costs beyond the simulation (a benchmark script, not a test).

1. ``timeit`` (best of 7 repeats of 1,000 calls, the calling thread's CPU time) of
   ``VecEnvCore.step`` with ``copy=True`` and ``copy=False`` against ``VecEnvCore.rollout`` of
   one row (the simulation alone), in raw mode with the robots standing still (action 12), so
   that every call simulates the same step;
2. ``VecEnvCore.step`` with ``copy=True`` and ``copy=False`` in avoidance mode on the same
   trajectories (same starts, same random actions), taking turns on chunks of 64 steps: the
   mean CPU time of a step of each;
3. lockstep: on the same trajectories, ``rollout`` of a whole chunk (one robot at a time),
   ``rollout`` called once per row (every robot once per call, no info) and ``step`` with
   ``copy=False``, each as a ratio to the first.

Build the wheel in release first (see bench_vector.py), then
``python crates/py/bench/bench_step_cost.py [--num-envs 16]``.
"""

from __future__ import annotations

import argparse
import os
import time
import timeit
from collections.abc import Callable, Mapping
from typing import TypeVar

import numpy as np

import khepera_rl as k
from khepera_rl import _core

ENDLESS = 2**32 - 1
K = TypeVar("K")


def fixed_step(n: int) -> None:
    x = np.full(n, 12, dtype=np.int64)
    for copy in (True, False):
        core = _core.VecEnvCore(n, parallel=False, max_episode_steps=ENDLESS, step_mode="raw",
                                max_forward_steps=0, copy=copy)
        core.reset(np.arange(n, dtype=np.uint64))
        for name, call in (("step", lambda: core.step(x)),
                           ("rollout of one row", lambda: core.rollout(x[None]))):
            best = min(timeit.repeat(call, number=1000, repeat=7, timer=time.thread_time))
            best = best / 1000 * 1e6
            print(f"raw, {n:3} envs, copy={copy!s:5} {name:18} {best:8.2f} us")


def taking_turns(subjects: Mapping[K, Callable[[np.ndarray], object]], n: int,
                 chunks: int) -> dict[K, float]:
    """The seconds each subject spends on the same ``chunks`` random chunks of 64 action rows
    for ``n`` environments, the subjects taking turns chunk by chunk: the calling thread's CPU
    time (every subject here runs on it alone), which leaves out the time it waited for a
    core on a loaded machine."""
    rng = np.random.default_rng(0)
    spent = dict.fromkeys(subjects, 0.0)
    for _ in range(chunks):
        rows = rng.integers(0, 25, size=(64, n), dtype=np.int64)
        for name, run in subjects.items():
            start = time.thread_time()
            run(rows)
            spent[name] += time.thread_time() - start
    return spent


def stepping(core: _core.VecEnvCore) -> Callable[[np.ndarray], None]:
    def run(rows: np.ndarray) -> None:
        for row in rows:
            core.step(row)

    return run


def paired(n: int, chunks: int) -> None:
    cores = {}
    for copy in (True, False):
        env = k.KheperaAvoidVectorEnv(n, copy=copy, max_episode_steps=ENDLESS)
        env.reset(seed=0)
        cores[copy] = env._core
    spent = taking_turns({copy: stepping(core) for copy, core in cores.items()}, n, chunks)
    for copy, s in spent.items():
        print(f"avoidance, {n} envs, copy={copy!s:5} step {s / (chunks * 64) * 1e6:8.1f} us")


def lockstep(n: int, chunks: int) -> None:
    def env(copy: bool = True) -> k.KheperaAvoidVectorEnv:
        e = k.KheperaAvoidVectorEnv(n, max_episode_steps=ENDLESS, parallel=False, copy=copy)
        e.reset(seed=0)
        return e

    a, b, c = env(), env(), env(copy=False)
    subjects: dict[str, Callable[[np.ndarray], object]] = {
        "rollout of a chunk": lambda rows: a._core.rollout(rows),
        "rollout per row": lambda rows: [b._core.rollout(r[None]) for r in rows],
        "step, copy=False": lambda rows: [c.step(r) for r in rows],
    }
    spent = taking_turns(subjects, n, chunks)
    base = spent["rollout of a chunk"]
    for name, s in spent.items():
        print(f"lockstep, {n} envs, {name:18} {s / (chunks * 64) * 1e6:7.1f} us a row, "
              f"{base / s:.3f}x the chunked rollout")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--num-envs", type=int, default=16)
    parser.add_argument("--chunks", type=int, default=30)
    args = parser.parse_args()
    print(f"{os.cpu_count()} logical CPUs, load average {os.getloadavg()[0]:.1f}")
    for n in (1, args.num_envs):
        fixed_step(n)
    paired(args.num_envs, args.chunks)
    lockstep(args.num_envs, args.chunks)


if __name__ == "__main__":
    main()
