"""Every learner trained in one arena and tested frozen in each other built-in arena, beside the
Braitenberg vehicle tested in the same sessions.

    python examples/unseen_arenas.py                          # 30 seeds, the release binary
    KHEPERA=target/debug/khepera python examples/unseen_arenas.py --runs 5

For each learner and test arena it runs ``khepera train --learner L --runs N --test-arena A
--json`` (the paper's budget in ``--arena``, then the learned criterion's frozen test of each
seed in A) and, for the references, ``khepera compare --test-arena A --json`` (whose Braitenberg
and random cells are tested in the same sessions as the learners' criterion tests). Prints one
Markdown table per test arena (docs/REPRODUCTION.md holds its output). Needs only the Python
standard library and the ``khepera`` binary.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
from typing import Any

LEARNERS = ["qtable", "hamming1", "hamming2", "cluster", "dyna", "qcon", "mlp", "som", "som-qvec"]


def khepera(*args: str) -> Any:
    binary = os.environ.get("KHEPERA", "target/release/khepera")
    out = subprocess.run([binary, *args, "--json"], capture_output=True, text=True, check=True)
    return json.loads(out.stdout)


def share(distance: list[float], reference: list[float]) -> str:
    """Mean distance over the vehicle's mean distance; n/a where the vehicle goes nowhere."""
    ref = statistics.fmean(reference)
    return f"{statistics.fmean(distance) / ref:.2f}" if ref > 0 else "n/a (vehicle <= 0)"


def mean_std(values: list[float], precision: int) -> str:
    std = statistics.stdev(values) if len(values) > 1 else 0.0
    return f"{statistics.fmean(values) + 0.0:.{precision}f} ± {std:.{precision}f}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    parser.add_argument("--runs", type=int, default=30, help="seeds per learner (default 30)")
    parser.add_argument("--arena", default="a4", help="the learning arena (default a4)")
    parser.add_argument("--tests", default="empty,cluttered,corridor,maze,table",
                        help="the test arenas (default every built-in arena but a4)")
    parser.add_argument("--min-travel", default="0.5", help="the criterion's travel share (default 0.5)")
    args = parser.parse_args()
    common = ["--runs", str(args.runs), "--arena", args.arena, "--min-travel", args.min_travel]

    for test in args.tests.split(","):
        print(f"\n### Learned in `{args.arena}`, tested in `{test}` ({args.runs} seeds)\n")
        print("| subject | passes the criterion | L- | distance per run (mm) | x the vehicle's | "
              "F/B/S/C | 300-move test: L- | 300-move test: distance (mm) |")
        print("|---|---|---|---|---|---|---|---|")
        for learner in LEARNERS:
            out = khepera("train", "--learner", learner, "--test-arena", test, *common)
            verdicts = [run["criterion"] for run in out["runs"]]
            row(learner, verdicts, [v["distance_mm"] for v in verdicts],
                f"{mean_std([run['l_minus'] for run in out['runs']], 3)} | "
                f"{mean_std([run['distance_mm'] for run in out['runs']], 0)}")
        refs = khepera("compare", "--learners", "qtable", "--budget", "50", "--test-arena", test,
                       "--runs", str(args.runs), "--min-travel", args.min_travel)
        for name in ("braitenberg", "random"):
            cells = [c for c in refs["cells"] if c["subject"] == name]
            for c in cells:
                c["l_minus"] = c["after"]["negative"] / max(c["after"]["avoidance_moves"], 1)
            row(name, cells, [c["after"]["distance_mm"] / c["after"]["runs"] for c in cells], "- | -")


def row(name: str, tests: list[dict[str, Any]], distance: list[float], tail: str) -> None:
    """One subject's line: `tests` have `passed`, `l_minus`, `reference_mm` and `class`."""
    classes = [sum(t["class"] == c for t in tests) for c in ("forward", "backward", "small", "changes")]
    print(f"| {name} | {sum(t['passed'] for t in tests)}/{len(tests)} | "
          f"{mean_std([t['l_minus'] for t in tests], 3)} | {mean_std(distance, 0)} | "
          f"{share(distance, [t['reference_mm'] for t in tests])} | "
          f"{'/'.join(map(str, classes))} | {tail} |")

if __name__ == "__main__":
    main()
