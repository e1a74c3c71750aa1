"""Section 8's remedies measured: every learner, 30 seeds, under the travel criterion.

    python examples/remedies_tables.py --khepera target/debug/khepera --out remedies/

Runs `khepera compare` for each candidate remedy (learned in `a4`; tested in `a4` and, with
`--test-arena`, in `maze` and `table`), then `khepera train` at each learner's paper budget
with and without the best remedy, writes every JSON output to `--out` (a rerun reuses what is there; `--fresh` runs everything
again) and prints the Markdown
tables of docs/REPRODUCTION.md ("Section 8's remedies"). The commands are printed with them.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
from pathlib import Path
from typing import Any

LEARNERS = ["qtable", "hamming1", "hamming2", "cluster", "dyna", "qcon", "mlp", "som", "som-qvec"]
CANDIDATES = {
    "none": [],
    "forbid": ["--forbid", "shuttle"],
    "reflexes": ["--reflexes", "braitenberg"],
    "forward": ["--reward", "forward"],
    "forbid-forward": ["--forbid", "shuttle", "--reward", "forward"],
    "all": ["--forbid", "shuttle", "--reward", "forward", "--reflexes", "braitenberg"],
}
ARENAS = ["a4", "maze", "table"]


FRESH = False
"""Run every command again, even when its JSON is already in `--out` (`--fresh`)."""


def khepera(binary: str, args: list[str], out: Path) -> dict[str, Any]:
    if FRESH or not out.exists():
        print(f"    nice -n 10 khepera {' '.join(args)} --json", flush=True)
        text = subprocess.run(
            ["nice", "-n", "10", binary, *args, "--json"], check=True, capture_output=True, text=True
        ).stdout
        out.write_text(text)
    data: dict[str, Any] = json.loads(out.read_text())
    return data


def arena_args(arena: str) -> list[str]:
    return [] if arena == "a4" else ["--test-arena", arena]


def moves(value: float | None) -> str:
    return "never" if value is None else f"{value:.0f}"


def compare_tables(binary: str, out: Path) -> tuple[dict[str, dict[str, Any]], str]:
    """The comparison tables of every arena; returns the vehicle's test per arena and the best
    remedy: the most learner-seed cells that learn in `a4`, ties by the lower sum of median
    moves (the registered rule)."""
    vehicle: dict[str, dict[str, Any]] = {}
    best_name = ""
    for arena in ARENAS:
        rows = {}
        for name, remedy in CANDIDATES.items():
            args = ["compare", "--runs", "30", "--min-travel", "0.5", *remedy, *arena_args(arena)]
            data = khepera(binary, args, out / f"compare-{name}-{arena}.json")
            rows[name] = {r["subject"]: r for r in data["rows"]}
        vehicle[arena] = rows["none"]["braitenberg"]["after"]
        v = vehicle[arena]
        print(
            f"\n**Learned in `a4`, tested in `{arena}`** (Braitenberg vehicle: L- "
            f"{v['l_minus']['mean']:.3f}, {v['distance_mm']['mean']:.0f} mm per test run). Each "
            "cell: seeds that learn / seeds whose final test is mostly forward, out of 30; median "
            "moves to learn.\n"
        )
        print("| learner | " + " | ".join(CANDIDATES) + " |")
        print("|---|" + "---|" * len(CANDIDATES))
        total = dict.fromkeys(CANDIDATES, 0)
        medians = dict.fromkeys(CANDIDATES, 0.0)
        for learner in LEARNERS:
            cells = []
            for name in CANDIDATES:
                r = rows[name][learner]
                learned = round((1 - r["never"]) * r["runs"])
                total[name] += learned
                median = r["moves_to_learn"]["median"]
                medians[name] += float("inf") if median is None else median
                cells.append(
                    f"{learned}/{r['classes']['forward']} · {moves(r['moves_to_learn']['median'])}"
                )
            print(f"| {learner} | " + " | ".join(cells) + " |")
        print("| **learned cells** | " + " | ".join(f"**{t}/270**" for t in total.values()) + " |")
        if arena == "a4":
            best_name = min(CANDIDATES, key=lambda n: (-total[n], medians[n]))
            print(f"\nThe best remedy by the rule: `{best_name}`.")
        best = rows[best_name]
        print(
            f"\nWith the best remedy (`{best_name}`), the final test (the passing one, or the last) beside the "
            f"vehicle's in `{arena}`:\n"
        )
        print("| learner | L- | distance (mm) | share of the vehicle's |")
        print("|---|---|---|---|")
        for learner in LEARNERS:
            a = best[learner]["after"]
            share = a["distance_mm"]["mean"] / v["distance_mm"]["mean"]
            print(
                f"| {learner} | {a['l_minus']['mean']:.3f} | {a['distance_mm']['mean']:.0f} | "
                f"{share:.2f} |"
            )
    return vehicle, best_name


def train_tables(binary: str, out: Path, vehicle: dict[str, dict[str, Any]], best: str) -> None:
    for arena in ARENAS:
        bound = vehicle[arena]["l_minus"]["mean"] + 0.02
        print(
            f"\n**`khepera train` at the paper's budget, tested in `{arena}`** (the criterion's "
            f"frozen test after learning; the vehicle's L- there + 0.02 = {bound:.3f}).\n"
        )
        print(
            "| learner | remedy | passes | mostly forward | L- | distance (mm) | share of the "
            "vehicle's | L- < vehicle's + 0.02 and share >= 0.5 |"
        )
        print("|---|---|---|---|---|---|---|---|")
        for learner in LEARNERS:
            for name in ["none", best]:
                args = ["train", "--learner", learner, "--runs", "30", *CANDIDATES[name]]
                data = khepera(binary, args + arena_args(arena), out / f"train-{name}-{arena}-{learner}.json")
                c = [run["criterion"] for run in data["runs"]]
                l_minus = statistics.mean(x["l_minus"] for x in c)
                distance = statistics.mean(x["distance_mm"] for x in c)
                reference = statistics.mean(x["reference_mm"] for x in c)
                passed = sum(x["passed"] for x in c)
                forward = sum(x["class"] == "forward" for x in c)
                ok = l_minus < bound and distance >= 0.5 * reference
                print(
                    f"| {learner} | {name} | {passed}/30 | {forward}/30 | {l_minus:.3f} | "
                    f"{distance:.0f} | {distance / reference:.2f} | {'yes' if ok else 'no'} |"
                )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--khepera", default="khepera", help="the khepera binary")
    parser.add_argument("--out", type=Path, default=Path("remedies"), help="JSON directory")
    parser.add_argument(
        "--fresh", action="store_true", help="run every command again, ignoring JSON in --out"
    )
    args = parser.parse_args()
    global FRESH
    FRESH = args.fresh
    args.out.mkdir(parents=True, exist_ok=True)
    vehicle, best = compare_tables(args.khepera, args.out)
    train_tables(args.khepera, args.out, vehicle, best)


if __name__ == "__main__":
    main()
