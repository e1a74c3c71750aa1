"""Throughput of the khepera_rl environments (a benchmark script, not a test).

Reports single-environment steps/s (with gymnasium.utils.performance.benchmark_step: the
Python env, action sampling included) and vector-environment env-steps/s for N simulators
stepped in one Rust call (actions drawn beforehand with numpy). Build the wheel in release
first:

    maturin build --release -m crates/py/Cargo.toml -o target/py-wheels && pip install ...
    python crates/py/bench/bench_env.py [--seconds 3] [--num-envs 16]
"""

from __future__ import annotations

import argparse
import os
import platform
import subprocess
import time

import numpy as np
from gymnasium.utils.performance import benchmark_step

import khepera_rl as k


def machine() -> str:
    try:
        out = subprocess.run(["lscpu"], capture_output=True, text=True, check=True).stdout
        model = next(
            (line.split(":", 1)[1].strip() for line in out.splitlines() if line.startswith("Model name")),
            platform.processor(),
        )
    except (OSError, subprocess.CalledProcessError):
        model = platform.processor() or platform.machine()
    return f"{model}, {os.cpu_count()} logical CPUs"


def single(step_mode: str, seconds: float) -> tuple[float, float]:
    env = k.KheperaAvoidEnv(step_mode=step_mode)  # type: ignore[arg-type]
    env.reset(seed=0)
    rate = benchmark_step(env, target_duration=seconds, seed=0)
    # Control steps per env step (the automatic forward moves of avoidance mode).
    env.reset(seed=1)
    forward = [env.step(env.action_space.sample())[4]["forward_steps"] for _ in range(2000)]
    return rate, 1.0 + float(np.mean(forward))


def vector(num_envs: int, step_mode: str, parallel: bool, seconds: float) -> float:
    envs = k.KheperaAvoidVectorEnv(num_envs=num_envs, step_mode=step_mode, parallel=parallel)  # type: ignore[arg-type]
    envs.reset(seed=0)
    actions = np.random.default_rng(0).integers(0, 25, size=(1024, num_envs), dtype=np.int64)
    steps, start = 0, time.perf_counter()
    while (elapsed := time.perf_counter() - start) < seconds:
        for row in actions[:64]:
            envs.step(row)
        steps += 64
        actions = np.roll(actions, 64, axis=0)
    return steps * num_envs / elapsed


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=3.0)
    parser.add_argument("--num-envs", type=int, default=16)
    args = parser.parse_args()
    print(f"machine: {machine()}")
    print(f"khepera_rl {k.__version__}, numpy {np.__version__}")
    for mode in ("avoidance", "raw"):
        rate, control = single(mode, args.seconds)
        print(
            f"single env, {mode:9} mode: {rate:10,.0f} steps/s"
            f"  ({control:.2f} control steps per env step; target 50,000 steps/s)"
        )
    for mode in ("avoidance", "raw"):
        for parallel in (False, True):
            rate = vector(args.num_envs, mode, parallel, args.seconds)
            how = "parallel  " if parallel else "sequential"
            print(
                f"{args.num_envs}-env vector, {mode:9} mode, {how}: {rate:12,.0f} env-steps/s"
                "  (target 300,000 env-steps/s)"
            )


if __name__ == "__main__":
    main()
