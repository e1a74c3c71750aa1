"""The paper's learners and Stable-Baselines3 agents in one table, under the same criterion.

    python examples/baselines_table.py                       # 30 seeds, a local Ray
    python examples/baselines_table.py --address auto        # an existing Ray cluster
    RAY_ADDRESS=ray://head:10001 python examples/baselines_table.py

The paper's learners run in Rust (``khepera_rl.compare``, parallel over this machine's cores);
the agents (``khepera_rl.baselines``) one Ray task per (agent, seed). Prints a Markdown table
(docs/REPRODUCTION.md holds its output) and, with ``--json FILE``, writes the agents' cells.
"""

from __future__ import annotations

import argparse
import json
import math
from typing import Any

import khepera_rl as k
from khepera_rl.baselines import HYPERPARAMETERS, compare_agents
from khepera_rl.sweep import to_json


def moves(row: dict[str, Any]) -> str:
    def one(x: float) -> str:
        return "never" if math.isinf(x) else f"{x:.0f}"

    return f"{one(row['median'])} [{one(row['q1'])}, {one(row['q3'])}]"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    parser.add_argument("--runs", type=int, default=30, help="seeds per subject (default 30)")
    parser.add_argument("--seed", type=int, default=1, help="first seed (default 1)")
    parser.add_argument("--agents", default="dqn,ppo,a2c", help="SB3 agents (default dqn,ppo,a2c)")
    parser.add_argument("--address", default=None, help="a Ray cluster (default RAY_ADDRESS or local)")
    parser.add_argument("--json", default=None, help="write the agents' cells here")
    parser.add_argument(
        "--min-travel",
        type=float,
        default=0.5,
        help="the criterion's travel share of the Braitenberg vehicle's (default 0.5; 0: L- and L+ alone)",
    )
    args = parser.parse_args()

    learners = k.compare(runs=args.runs, seed=args.seed, curves=False, min_travel=args.min_travel)
    agents = compare_agents(
        args.agents.split(","),
        runs=args.runs,
        seed=args.seed,
        backend="ray",
        address=args.address,
        min_travel=args.min_travel,
    )
    rows = [{key: learners[key][i] for key in learners} for i in range(learners.num_rows)]
    rows += [{key: agents[key][i] for key in agents} for i in range(agents.num_rows)]
    travel = (
        f", net distance >= {args.min_travel} x the Braitenberg vehicle's" if args.min_travel else ""
    )
    c = learners.config
    print(f"{args.runs} seeds from {args.seed}; criterion: every {c['every']} moves, "
          f"{c['test_moves']} test moves per start, L- <= {c['max_collisions']}, "
          f"L+ >= {c['min_positive']}{travel}; budget {c['budget']} moves")
    print(f"agents' changes from SB3's defaults: {json.dumps(HYPERPARAMETERS)}\n")
    print("| subject | moves to learn, median [q1, q3] | never | updates | memory | L+ | L- | G | distance mm |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        updates = "" if math.isnan(float(r["updates"])) else f"{float(r['updates']):.0f}"
        memory = "" if math.isnan(float(r["memory"])) else f"{float(r['memory']):.4g}"
        print(
            f"| {r['learner']} | {moves(r)} | {float(r['share_never']):.2f} | {updates} | {memory} "
            f"| {float(r['l_plus_mean']):.3f} | {float(r['l_minus_mean']):.3f} "
            f"| {float(r['g_mean']):.3f} | {float(r['distance_mm_mean']):.0f} |"
        )
    if args.json:
        with open(args.json, "w", encoding="utf-8") as f:
            f.write(to_json(agents))


if __name__ == "__main__":
    main()
