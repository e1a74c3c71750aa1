"""Runs and training over several seeds, as tables of numpy arrays (``dict`` subclasses that
``pandas.DataFrame`` loads)."""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from khepera_rl import _core

if TYPE_CHECKING:
    from typing_extensions import Unpack

    from khepera_rl._core import RunSettings


class Table(dict[str, npt.NDArray[Any]]):
    """A table: column names to equal-length numpy arrays. It is a ``dict``, so
    ``pandas.DataFrame(table)`` loads it; :meth:`to_pandas` does the same."""

    @property
    def num_rows(self) -> int:
        """The number of rows (0 for a table without columns)."""
        return len(next(iter(self.values()))) if self else 0

    def to_pandas(self) -> Any:
        """The table as a ``pandas.DataFrame`` (pandas, not a dependency of the package, is
        imported only here)."""
        return importlib.import_module("pandas").DataFrame(self)


class RunResults(Table):
    """What :func:`run` and :meth:`Learner.train` return. The object itself is the
    ``summary`` table, so ``pandas.DataFrame(results)`` is one row per run phase; the two
    other tables are attributes.

    Numbers are float64 (each indicator the shortest decimal of the 32-bit value computed) and
    int64 (a seed of 2^63 or more makes the ``seed`` column uint64).

    - the summary (``results``, also ``results.summary``): ``name``, ``seed``, ``phase``
      (``run`` for a fixed controller or a trained learner, ``learning`` and ``test`` for a
      training), the final ``avoidance_moves``, ``steps``, ``positive``, ``negative``,
      ``encounters``, ``l_plus``, ``l_minus``, ``g``, ``distance_mm``, learning ``updates`` and
      ``memory`` (the paper's memory figure: % of non-null table entries, or connections; NaN
      for fixed controllers);
    - ``results.curves``: one row per avoidance move: ``name``, ``seed``, ``phase``, ``move``
      (1-based), and the running ``l_plus``, ``l_minus``, ``g``, ``distance_mm``;
    - ``results.traces``: one row per recorded pose (``record_trace=True``): ``name``,
      ``seed``, ``phase``, ``step``, ``x``, ``y`` (mm), ``heading`` (rad).
    """

    curves: Table
    traces: Table

    def __init__(
        self,
        summary: dict[str, npt.NDArray[Any]],
        curves: dict[str, npt.NDArray[Any]],
        traces: dict[str, npt.NDArray[Any]],
    ) -> None:
        super().__init__(summary)
        self.curves = Table(curves)
        self.traces = Table(traces)

    @classmethod
    def from_core(cls, tables: dict[str, dict[str, npt.NDArray[Any]]]) -> RunResults:
        """The tables the native module returns (``summary``, ``curves``, ``traces``)."""
        return cls(tables["summary"], tables["curves"], tables["traces"])

    @property
    def summary(self) -> Table:
        """The summary table (the object itself, as a plain :class:`Table`)."""
        return Table(self)

    def __reduce__(self) -> tuple[Any, ...]:
        return (RunResults, (dict(self), dict(self.curves), dict(self.traces)))

    def __repr__(self) -> str:
        return (
            f"RunResults({self.num_rows} summary rows, {self.curves.num_rows} curve rows, "
            f"{self.traces.num_rows} trace rows)"
        )


def run(controller: str | _core.Learner, **settings: Unpack[RunSettings]) -> RunResults:
    """Runs a controller, or trains a learner, once per seed, in parallel in Rust with the GIL
    released (Ctrl-C stops it).

    Args:
        controller: ``"braitenberg"`` or ``"random"`` (the benchmarks of figures 3 and 14), run
            for ``steps`` control steps; a learner name (see :func:`learner_names`), trained
            afresh per seed for ``iterations`` avoidance moves (default: the paper's budget)
            and then tested greedily for ``test_moves``; or a trained :class:`Learner`, run
            greedily for ``steps`` control steps.
        **settings: the keyword settings, ``RunSettings`` of ``khepera_rl/_core.pyi``,
            declared once with their defaults and ranges in
            ``khepera_lab::settings::RunSettings``: ``arena`` (a name or a path), ``seeds`` (the
            runs' seeds, default ``0..4``: each seeds the start pose, the simulator's noise and
            the learner), ``steps`` (control steps of a controller run, default 1000),
            ``iterations``, ``test_moves`` (default 300) and ``max_steps_per_move`` (default
            50) of a training, ``record_trace`` (keep every pose in ``traces``), and, as
            :func:`compare`'s, the readings of a learner trained afresh (a trained
            :class:`Learner` keeps its own), ``braitenberg_rounding``, the simulator's
            ``robot_model`` and noise, section 8's remedies (a trained :class:`Learner` may be
            given ``reflexes`` here too) and the ``recipe``.

    Returns:
        A :class:`RunResults`: the summary table, with ``curves`` and ``traces``.

    Raises:
        TypeError: a keyword that is not a setting of ``RunSettings``.
        ConfigError: an unknown controller, a seed or count outside its range or a setting of
            the wrong type (a ``ValueError``; the message names it).
        ArenaError: the arena cannot be loaded.
        MissingFileError: the arena file does not exist (a ``FileNotFoundError``).
        ModelError: a trained :class:`Learner` of another robot than ``robot_model``.
    """
    return RunResults.from_core(_core.run(controller, **settings))
