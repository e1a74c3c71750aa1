"""Sweeps of comparison cells (a learner, a reference or a Stable-Baselines3 agent, one seed,
one configuration) in this process or on Ray.

With ``backend="ray"`` every cell is a Ray task. Without an address (and no ``RAY_ADDRESS``)
a local Ray starts in this process, on this machine's CPUs (``num_cpus`` caps them): nothing to
set up. A Ray the sweep started (or connected to) is shut down when the sweep ends, whether it
succeeded or failed; a Ray already initialized by the caller is used and left running. With ``address="ray://HOST:10001"``, ``address="auto"`` or ``RAY_ADDRESS``, the cells
run on that cluster, whose nodes need ``khepera_rl`` installed (with the ``baselines`` extra
for agents). The results are the same whichever backend ran them: every cell owns its
simulators and learner, seeded from its own seed, and the cells come back in the order given.
"""

from __future__ import annotations

import importlib
import json
import math
import os
import sys
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from khepera_rl import _core
from khepera_rl.comparison import ComparisonResults, compare, judge
from khepera_rl.errors import ConfigError

REFERENCES = ("braitenberg", "random")

# compare()'s settings, with their defaults (declared once, in khepera_lab::settings).
_COMPARE = _core.settings_defaults("compare")

# compare()'s settings that a judge() of a reference takes too (the seed is the cell's own).
_TEST_SETTINGS = tuple(
    k for k in _core.settings_defaults("judge") if k in _COMPARE and k != "seed"
)

# compare()'s settings that change a reference's test but that judge() does not take: a
# reference cell refuses them unless they are compare()'s defaults. (test_arena is judge()'s
# arena; the other settings are the learners' own and leave a reference's test unchanged.)
_SIMULATION_SETTINGS = (
    "wheel_noise",
    "sensor_gain_noise",
    "sensor_offset_noise",
    "braitenberg_rounding",
)


@dataclass(frozen=True)
class SweepCell:
    """One cell: ``subject`` (a learner name of :func:`khepera_rl.learner_names`,
    ``"braitenberg"``, ``"random"``, or ``"sb3-dqn"``, ``"sb3-ppo"``, ``"sb3-a2c"``), its
    ``seed``, and :func:`khepera_rl.compare`'s keyword settings (``budget``, ``every``,
    ``test_moves``, ``arena``, ...). A reference cell is tested in ``test_arena`` if given,
    else in ``arena``; it refuses noise and ``braitenberg_rounding`` settings other than
    :func:`khepera_rl.compare`'s defaults, which its test cannot honour."""

    subject: str
    seed: int
    settings: dict[str, Any] = field(default_factory=dict)


def _scalar(value: Any) -> Any:
    """A numpy scalar as the Python value it holds."""
    return value.item() if isinstance(value, np.generic) else value


def run_cell(cell: SweepCell) -> dict[str, Any]:
    """Runs one cell in this process; returns its row of :func:`khepera_rl.compare`'s
    ``cells`` table as plain Python values.

    Raises:
        ConfigError: an unknown subject, a setting out of its range, or a reference cell with
            a noise or ``braitenberg_rounding`` setting other than the default.
    """
    settings = dict(cell.settings)
    if cell.subject.startswith("sb3-"):
        from khepera_rl.baselines import AgentConfig, agent_cell

        return agent_cell(AgentConfig(cell.subject.removeprefix("sb3-"), **settings), cell.seed)
    if cell.subject in REFERENCES:
        unsupported = sorted(
            k for k, v in settings.items() if k in _SIMULATION_SETTINGS and v != _COMPARE[k]
        )
        if unsupported:
            raise ConfigError(
                f"a reference cell ({cell.subject}) cannot honour {', '.join(unsupported)}: "
                "its test runs in the default simulator with the default Braitenberg rounding"
            )
        test = {k: v for k, v in settings.items() if k in _TEST_SETTINGS}
        if settings.get("test_arena") is not None:
            test["arena"] = settings["test_arena"]
        out = judge(cell.subject, seed=cell.seed, **test)
        return {
            "subject": cell.subject,
            "kind": "reference",
            "seed": cell.seed,
            "moves_to_learn": math.nan,
            "learned": False,
            "learning_time_s": math.nan,
            "moves": 0,
            "updates": 0,
            "memory_kind": "",
            "memory": math.nan,
            "memory_is_table": False,
            "tests": 1,
            "passed": out["passed"],
            "l_plus": out["l_plus"],
            "l_minus": out["l_minus"],
            "g": out["g"],
            "distance_mm_per_run": out["distance_mm"],
            "reference_mm_per_run": out["reference_mm"],
            "class": out["class"],
            "test_moves": out["test_moves"],
            "steps": out["steps"],
        }
    if cell.subject not in _core.learner_names():
        raise ConfigError(
            f"unknown subject {cell.subject!r} (learners: {', '.join(_core.learner_names())}; "
            f"references: {', '.join(REFERENCES)}; agents: sb3-dqn, sb3-ppo, sb3-a2c)"
        )
    result = compare([cell.subject], runs=1, seed=cell.seed, curves=False, **settings)
    return {key: _scalar(column[0]) for key, column in result.cells.items()}


def _remote_runner(address: str | None, num_cpus: int | None) -> tuple[Any, Any, bool]:
    """Ray, the cell as a Ray task, and whether this call started Ray (a connection or a local
    Ray of its own, which the sweep shuts down when it is done; a Ray the caller started is
    left running)."""
    try:
        import ray
    except ImportError as e:  # pragma: no cover - depends on the installation
        raise ImportError('backend="ray" needs ray: pip install "khepera_rl[baselines]"') from e
    started = not ray.is_initialized()
    if started:
        address = address or os.environ.get("RAY_ADDRESS")
        if address:
            ray.init(address=address)
        else:
            ray.init(num_cpus=num_cpus, include_dashboard=False, log_to_driver=False)
    return ray, ray.remote(run_cell), started


def _progress(total: int, label: str) -> Any:
    try:
        tqdm = importlib.import_module("tqdm").tqdm
    except ImportError:
        return None
    return tqdm(total=total, desc=label, unit="cell", file=sys.stderr)


def _run(cells: Sequence[SweepCell], backend: str, address: str | None, num_cpus: int | None,
         progress: bool) -> list[dict[str, Any]]:
    bar = _progress(len(cells), f"{len(cells)} cells ({backend})") if progress else None
    done = 0

    def tick() -> None:
        nonlocal done
        done += 1
        if bar is not None:
            bar.update(1)
        elif progress:
            print(f"\r{done}/{len(cells)} cells", end="", file=sys.stderr, flush=True)

    try:
        if backend == "local":
            out = []
            for cell in cells:
                out.append(run_cell(cell))
                tick()
            return out
        if backend != "ray":
            raise ConfigError(f'backend must be "local" or "ray", not {backend!r}')
        ray, remote, started = _remote_runner(address, num_cpus)
        try:
            refs = [remote.remote(cell) for cell in cells]
            index = {ref: i for i, ref in enumerate(refs)}
            results: list[dict[str, Any] | None] = [None] * len(refs)
            pending = list(refs)
            while pending:
                ready, pending = ray.wait(pending, num_returns=1)
                for ref in ready:
                    results[index[ref]] = ray.get(ref)
                    tick()
            return [r for r in results if r is not None]
        finally:
            if started:
                ray.shutdown()
    finally:
        if bar is not None:
            bar.close()
        elif progress:
            print(file=sys.stderr)


def _table(rows: Iterable[dict[str, Any]]) -> dict[str, np.ndarray]:
    rows = list(rows)
    if not rows:
        return {}
    return {key: np.asarray([r[key] for r in rows]) for key in rows[0]}


def sweep(
    cells: Sequence[SweepCell],
    *,
    backend: str = "ray",
    address: str | None = None,
    num_cpus: int | None = None,
    progress: bool = True,
) -> ComparisonResults:
    """Runs ``cells`` and returns them as a :class:`ComparisonResults`: the ``cells`` table
    in the order given, one row per subject (in order of first appearance) with
    :func:`khepera_rl.compare`'s fields computed by the same rules (type-7 quartiles with
    never counted as +inf, sample standard deviations; ``speed_up`` over ``qtable`` when it is
    swept too, within the subject's budget), no curves, ``config`` naming the backend's cells.
    A subject's ``budget`` and ``seconds_per_move`` are those of its first cell (default 5000
    and 0.4, as :func:`khepera_rl.compare`'s).

    Args:
        cells: the cells.
        backend: ``"ray"`` (a task per cell) or ``"local"`` (one after the other here).
        address: the Ray cluster (default: ``RAY_ADDRESS``, else a local Ray in-process).
        num_cpus: with a local Ray, the CPUs it may use (default: all).
        progress: a progress bar over the cells on stderr.

    Raises:
        ConfigError: an unknown subject or backend, or a setting out of its range.
    """
    from khepera_rl.baselines import summarize

    results = _run(cells, backend, address, num_cpus, progress)
    by_subject: dict[str, list[dict[str, Any]]] = {}
    for r in results:
        by_subject.setdefault(str(r["subject"]), []).append(r)
    settings: dict[str, dict[str, Any]] = {}
    for c in cells:
        settings.setdefault(c.subject, c.settings)
    rows = [
        summarize(
            group,
            seconds_per_move=float(
                settings[str(group[0]["subject"])].get("seconds_per_move", _COMPARE["seconds_per_move"])
            ),
        )
        for group in by_subject.values()
    ]
    qtable = next((r["median"] for r in rows if r["learner"] == "qtable"), None)
    for row in rows:
        budget = int(settings[str(row["learner"])].get("budget", _COMPARE["budget"]))
        row["speed_up"], row["speed_up_kind"] = _speed_up(row, qtable, budget)
    total = int(sum(int(r["steps"]) for r in results))
    config = {"cells": [[c.subject, c.seed, c.settings] for c in cells]}
    return ComparisonResults(_table(rows), _table(results), {}, config, total)


def _speed_up(row: dict[str, Any], qtable: float | None, budget: int) -> tuple[float, str]:
    """``compare``'s speed-up over ``qtable`` within the row's ``budget``: a factor, at
    least, at most, or unknown."""
    if qtable is None or row["kind"] == "reference":
        return math.nan, ""
    q, l = qtable, row["median"]
    if math.isfinite(q) and math.isfinite(l):
        return q / max(l, 1.0), "factor"
    if math.isfinite(l):
        return budget / max(l, 1.0), "at_least"
    if math.isfinite(q):
        return q / budget, "at_most"
    return math.nan, "unknown"


def to_json(results: ComparisonResults) -> str:
    """The results as JSON text, columns in order, floats exactly (NaN and inf as JSON's
    extensions): two runs give the same bytes exactly when they found the same numbers."""

    def plain(table: dict[str, np.ndarray]) -> dict[str, list[Any]]:
        return {k: [_scalar(v) for v in column] for k, column in table.items()}

    return json.dumps(
        {
            "rows": plain(results),
            "cells": plain(results.cells),
            "config": results.config,
            "total_steps": results.total_steps,
        },
        sort_keys=False,
    )


__all__ = ["REFERENCES", "SweepCell", "run_cell", "sweep", "to_json"]
