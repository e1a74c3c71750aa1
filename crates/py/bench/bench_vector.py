"""The vector environment against the single-thread simulator (a benchmark script, not a test).

Every subject steps the same ``num_envs`` robots from the same starts (``reset(seed=0)``)
through the same uniform random discrete actions, so all of them simulate the same
trajectories and differ only in how they are driven:

- ``simulator``: the Rust core stepping one environment at a time in a loop on one thread
  (``VecEnvCore.rollout``: each environment through its chunk of actions, no Python, no info);
- ``vector seq`` / ``vector par``: ``KheperaAvoidVectorEnv.step`` called from Python once per
  row of actions (every output, the info dict with its masks, the autoreset checks), on one
  thread / split over rayon's threads;
- ``kept seq`` / ``kept par``: the same with ``copy=False`` (the env's own arrays returned and
  the info's arrays kept from step to step).

Episodes are not truncated (``max_episode_steps`` 2**32 - 1), so the trajectories stay the
same. The subjects take turns on chunks of ``--chunk`` rows, and each round sums each
subject's time over ``--chunks`` turns: a machine loaded by other work slows every subject of
a round alike, and the ratios (env-steps per second over the simulator's, in the same round)
are reported with their median over the rounds. The one-thread subjects' ratios are also
reported in the calling thread's CPU time, which leaves out the time it waited for a core:
on a loaded machine they spread far less than the wall-time ones. Build the wheel in release
first:

    maturin build --release -m crates/py/Cargo.toml -o target/py-wheels && pip install ...
    python crates/py/bench/bench_vector.py [--rounds 5] [--chunks 20] [--num-envs 16]
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import time
from collections.abc import Callable

import numpy as np

import khepera_rl as k

ENDLESS = 2**32 - 1


def subjects(num_envs: int) -> dict[str, Callable[[np.ndarray], None]]:
    def vector(parallel: bool, copy: bool) -> Callable[[np.ndarray], None]:
        envs = k.KheperaAvoidVectorEnv(
            num_envs=num_envs, parallel=parallel, copy=copy, max_episode_steps=ENDLESS
        )
        envs.reset(seed=0)

        def run(chunk: np.ndarray) -> None:
            for row in chunk:
                envs.step(row)

        return run

    reference = k.KheperaAvoidVectorEnv(
        num_envs=num_envs, parallel=False, max_episode_steps=ENDLESS
    )
    reference.reset(seed=0)
    core = reference._core
    return {
        "simulator": lambda chunk: (core.rollout(chunk), None)[1],
        "vector seq": vector(False, True),
        "vector par": vector(True, True),
        "kept seq": vector(False, False),
        "kept par": vector(True, False),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--chunks", type=int, default=20)
    parser.add_argument("--chunk", type=int, default=64)
    parser.add_argument("--num-envs", type=int, default=16)
    args = parser.parse_args()
    n = args.num_envs
    print(f"khepera_rl {k.__version__}, {platform.processor() or platform.machine()}, "
          f"{os.cpu_count()} logical CPUs, load average {os.getloadavg()[0]:.1f}")
    run = subjects(n)
    rng = np.random.default_rng(0)
    rates: dict[str, list[float]] = {name: [] for name in run}
    cpu_rates: dict[str, list[float]] = {name: [] for name in run}
    for _ in range(args.rounds):
        spent = dict.fromkeys(run, 0.0)
        cpu = dict.fromkeys(run, 0.0)
        for _ in range(args.chunks):
            chunk = rng.integers(0, 25, size=(args.chunk, n), dtype=np.int64)
            for name, step in run.items():
                start, start_cpu = time.perf_counter(), time.thread_time()
                step(chunk)
                cpu[name] += time.thread_time() - start_cpu
                spent[name] += time.perf_counter() - start
        for name in run:
            rates[name].append(args.chunks * args.chunk * n / spent[name])
            cpu_rates[name].append(args.chunks * args.chunk * n / cpu[name])
    print(f"load average after: {os.getloadavg()[0]:.1f}")
    for name, r in rates.items():
        print(f"{name:11} median {statistics.median(r):10,.0f} env-steps/s"
              f"  (rounds: {', '.join(f'{x:,.0f}' for x in r)})")
    sim = rates["simulator"]
    for name in list(run)[1:]:
        ratios = [x / s for x, s in zip(rates[name], sim)]
        print(f"{name:11} / simulator: median {statistics.median(ratios):.3f}"
              f"  (rounds: {', '.join(f'{x:.3f}' for x in ratios)})")
    # The calling thread's CPU time leaves out the time it waited for a core (the machine's
    # load, not the code): a one-thread subject's cost per env-step, against the simulator's.
    sim = cpu_rates["simulator"]
    for name in (name for name in run if name.endswith("seq")):
        ratios = [x / s for x, s in zip(cpu_rates[name], sim)]
        print(f"{name:11} / simulator, CPU time: median {statistics.median(ratios):.3f}"
              f"  (rounds: {', '.join(f'{x:.3f}' for x in ratios)})")


if __name__ == "__main__":
    main()
