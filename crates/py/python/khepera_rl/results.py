"""Runs and training over several seeds, as plain dicts of numpy arrays."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TypedDict

import numpy as np
import numpy.typing as npt

from khepera_rl import _core


class RunResults(TypedDict):
    """What :func:`run` returns: three tables, each a dict of equal-length numpy arrays
    (``pandas.DataFrame(results["curves"])`` loads one).

    - ``summary``: one row per run phase: ``name``, ``seed``, ``phase`` (``run`` for a fixed
      controller or a trained learner, ``learning`` and ``test`` for a training), the final
      ``avoidance_moves``, ``steps``, ``positive``, ``negative``, ``encounters``, ``l_plus``,
      ``l_minus``, ``g``, ``distance_mm``, learning ``updates`` and ``memory`` (the paper's
      memory figure: % of non-null table entries, or connections; NaN for fixed controllers);
    - ``curves``: one row per avoidance move: ``name``, ``seed``, ``phase``, ``move`` (1-based),
      and the running ``l_plus``, ``l_minus``, ``g``, ``distance_mm``;
    - ``traces``: one row per recorded pose (``record_trace=True``): ``name``, ``seed``,
      ``phase``, ``step``, ``x``, ``y`` (mm), ``heading`` (rad).
    """

    summary: dict[str, npt.NDArray[np.generic]]
    curves: dict[str, npt.NDArray[np.generic]]
    traces: dict[str, npt.NDArray[np.generic]]


def run(
    controller: str | _core.Learner,
    *,
    arena: str = "a4",
    seeds: Sequence[int] | None = None,
    steps: int = 1000,
    iterations: int | None = None,
    test_moves: int = 300,
    max_steps_per_move: int = 50,
    record_trace: bool = False,
) -> RunResults:
    """Runs a controller, or trains a learner, once per seed, in parallel in Rust with the GIL
    released (Ctrl-C stops it).

    Args:
        controller: ``"braitenberg"`` or ``"random"`` (the benchmarks of figures 3 and 14), run
            for ``steps`` control steps; a learner name (see :func:`learner_names`), trained
            afresh per seed for ``iterations`` avoidance moves (default: the paper's budget)
            and then tested greedily for ``test_moves``; or a trained :class:`Learner`, run
            greedily for ``steps`` control steps.
        arena: a built-in arena name (:func:`arena_names`) or a TOML file.
        seeds: the runs' seeds (default ``0..4``): each seeds the start pose, the simulator's
            noise and the learner.
        steps: control steps of a controller run.
        iterations: learning moves of a training.
        test_moves: avoidance moves of the test after a training.
        max_steps_per_move: a training phase gives up after this many control steps per
            requested avoidance move.
        record_trace: keep every pose in ``traces``.
    """
    return _core.run(
        controller,
        arena=arena,
        seeds=None if seeds is None else [int(s) for s in seeds],
        steps=steps,
        iterations=iterations,
        test_moves=test_moves,
        max_steps_per_move=max_steps_per_move,
        record_trace=record_trace,
    )  # type: ignore[return-value]
