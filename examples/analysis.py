"""Reproduce the paper's figures 6, 14 and 46 with matplotlib from khepera_rl runs.

    pip install ./crates/py matplotlib pandas
    python examples/analysis.py --out figures

- Figure 6: G(t), the distance to the obstacles, of the Braitenberg vehicle over 7 runs (mean
  and standard deviation).
- Figure 14: L-(t) after learning: plain Q-learning tested after 4000 learning iterations, the
  random behaviour and the Braitenberg vehicle, over 5 runs.
- Figure 46: every learner trained for its paper budget over 5 runs: real moves, learning
  updates and memory, with L+ and L- of the test after learning.

The runs come from ``khepera_rl.run``; when the lab's comparison module is bound
(``khepera_rl.compare``), figure 46 uses it instead.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

import khepera_rl as k


def mean_curve(curves: pd.DataFrame, column: str) -> pd.DataFrame:
    """Mean and standard deviation of ``column`` across seeds, move by move, over the moves
    every run reached."""
    shortest = curves.groupby("seed")["move"].max().min()
    wide = curves[curves["move"] <= shortest].pivot(index="move", columns="seed", values=column)
    return pd.DataFrame({"mean": wide.mean(axis=1), "std": wide.std(axis=1).fillna(0.0)})


def band(ax: plt.Axes, stats: pd.DataFrame, label: str) -> None:
    ax.plot(stats.index, stats["mean"], label=label)
    ax.fill_between(stats.index, stats["mean"] - stats["std"], stats["mean"] + stats["std"], alpha=0.2)


def figure6(arena: str, steps: int, out: Path) -> None:
    result = k.run("braitenberg", arena=arena, seeds=range(7), steps=steps)
    stats = mean_curve(pd.DataFrame(result["curves"]), "g")
    fig, ax = plt.subplots(figsize=(6, 4))
    band(ax, stats, "Braitenberg")
    ax.set(xlabel="avoidance moves t", ylabel="G(t) (higher: closer)", ylim=(0, 1.05),
           title="Figure 6: distance to the obstacles, Braitenberg, 7 runs")
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "figure6.png", dpi=120)
    plt.close(fig)


def figure14(arena: str, steps: int, test_moves: int, out: Path) -> None:
    seeds = range(5)
    learned = pd.DataFrame(k.run("qtable", arena=arena, seeds=seeds, iterations=4000,
                                 test_moves=test_moves)["curves"])
    random = pd.DataFrame(k.run("random", arena=arena, seeds=seeds, steps=steps)["curves"])
    braitenberg = pd.DataFrame(k.run("braitenberg", arena=arena, seeds=seeds, steps=steps)["curves"])
    fig, ax = plt.subplots(figsize=(6, 4))
    band(ax, mean_curve(learned[learned["phase"] == "test"], "l_minus"), "Q-learning after 4000 it.")
    band(ax, mean_curve(random, "l_minus"), "random")
    band(ax, mean_curve(braitenberg, "l_minus"), "Braitenberg")
    ax.set(xlabel="avoidance moves t", ylabel="L-(t)", ylim=(0, 1),
           title="Figure 14: negative reinforcements, 5 runs")
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "figure14.png", dpi=120)
    plt.close(fig)


def comparison(arena: str, test_moves: int) -> pd.DataFrame:
    rows = []
    for name in k.learner_names():
        summary = pd.DataFrame(k.run(name, arena=arena, seeds=range(5), test_moves=test_moves)["summary"])
        learning = summary[summary["phase"] == "learning"]
        test = summary[summary["phase"] == "test"]
        rows.append({
            "learner": name,
            "real moves": k.paper_budget(name),
            "updates": learning["updates"].mean(),
            "memory": learning["memory"].mean(),
            "test L+": test["l_plus"].mean(),
            "test L-": test["l_minus"].mean(),
        })
    return pd.DataFrame(rows).set_index("learner")


def figure46(arena: str, test_moves: int, out: Path) -> None:
    table = comparison(arena, test_moves)
    print(table.to_string(float_format=lambda v: f"{v:.3f}"))
    fig, axes = plt.subplots(1, 4, figsize=(15, 4))
    for ax, column in zip(axes, ["real moves", "updates", "memory", "test L-"]):
        table[column].plot.bar(ax=ax, color="tab:blue")
        ax.set(title=column, xlabel="")
        if column in ("real moves", "updates"):
            ax.set_yscale("log")
    axes[2].set_ylabel("% non-null entries (tables) / connections (networks)")
    fig.suptitle("Figure 46: implementations of Q-learning compared (5 runs each)")
    fig.tight_layout()
    fig.savefig(out / "figure46.png", dpi=120)
    plt.close(fig)
    table.to_csv(out / "figure46.csv")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("figures"))
    parser.add_argument("--arena", default="a4")
    parser.add_argument("--steps", type=int, default=2000, help="control steps of a fixed run")
    parser.add_argument("--test-moves", type=int, default=300)
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    figure6(args.arena, args.steps, args.out)
    figure14(args.arena, args.steps, args.test_moves, args.out)
    figure46(args.arena, args.test_moves, args.out)
    print(f"figures written to {args.out}/")


if __name__ == "__main__":
    main()
