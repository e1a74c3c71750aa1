"""The comparison of every learner under one objective learning criterion, as tables of numpy
arrays (``dict`` subclasses that ``pandas.DataFrame`` loads)."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from khepera_rl import _core
from khepera_rl.results import Table

if TYPE_CHECKING:
    from typing_extensions import Unpack

    from khepera_rl._core import CompareSettings, JudgeSettings


class ComparisonResults(Table):
    """What :func:`compare` returns. The object itself is the ``rows`` table (one row per
    subject), so ``pandas.DataFrame(results)`` is the comparison's result table; ``cells`` and
    ``curves`` are tables too, ``config`` and ``total_steps`` plain values.

    - the rows (``results``, also ``results.rows``): one row per subject: ``learner``,
      ``kind``, ``runs``, the ``median``, ``q1`` and ``q3`` of the moves to learn (never
      learned counted as +inf, so inf means "never"), ``share_never`` (for a reference: the
      share of seeds failing the criterion), ``learning_time_s`` (median, inf = never),
      ``updates`` (median over the seeds that learned, NaN if none), ``memory``,
      ``memory_is_table``, ``l_plus_mean``, ``l_plus_std``, ``l_minus_mean``, ``l_minus_std``,
      ``g_mean``, ``g_std``, ``distance_mm_mean``, ``distance_mm_std`` (after learning, over
      every seed), ``reference_mm_mean``, ``reference_mm_std`` (the Braitenberg vehicle's
      distance per run in the same tests), ``class_forward``, ``class_backward``,
      ``class_small``, ``class_changes`` (seeds in each behaviour class of figure 47), and
      ``speed_up`` over ``qtable`` (median moves of qtable over the learner's;
      NaN for references or without qtable) with ``speed_up_kind``: ``factor``, ``at_least``
      (qtable never learned), ``at_most`` (the learner never learned), ``unknown`` (both never)
      or empty;
    - ``results.cells``: one row per (subject, seed), learners first, then the references
      (``braitenberg``, ``random``), in seed order: first the columns of ``khepera compare
      --csv``, with its names and in its order: ``subject`` (the subject's name), ``seed``,
      ``moves_to_learn`` (real learning moves at the first passing test; NaN if never, and
      always NaN for a reference), ``moves`` (real learning moves made), ``updates``,
      ``memory_kind`` (``table_percent``, ``connections``, or empty for a reference),
      ``memory`` (% of non-null table entries or connections, NaN for a reference), ``tests``,
      ``passed`` (the reported test passes the criterion), the pooled indicators of the
      passing test (or of the last one) ``l_plus``, ``l_minus``, ``g``,
      ``distance_mm_per_run``, ``reference_mm_per_run`` (the Braitenberg vehicle's distance per
      run in the same test sessions), ``class`` (the test's behaviour class of figure 47:
      ``forward``, ``backward``, ``small`` or ``changes``) and ``steps`` (simulated control
      steps, learning and tests); then ``kind`` (``learner`` or ``reference``), ``learned``,
      ``learning_time_s`` (robot seconds, NaN if never), ``memory_is_table`` and
      ``test_moves`` (pooled avoidance moves of the reported test);
    - ``results.curves`` (with ``curves=True``): one row per learner and learning move:
      ``learner``, ``move`` (1-based), ``n`` (the seeds still learning at that move: a cell
      stops when it has learned), and the mean and standard deviation over those seeds of the
      running ``l_plus``, ``l_minus``, ``g`` and ``distance_mm`` of the learning session
      (``l_plus_mean``, ``l_plus_std``, ...). The references do not learn and have no curve;
    - ``results.config``: the settings (``arena``, ``test_arena``, ``budget``, ``horizon``, ``every``,
      ``test_moves``, ``max_collisions``, ``min_positive``, ``min_travel``, ``max_steps_per_move``,
      ``seconds_per_move``, ``seeds``);
    - ``results.total_steps``: simulated control steps of every cell.
    """

    cells: Table
    curves: Table
    config: dict[str, Any]
    total_steps: int

    def __init__(
        self,
        rows: dict[str, npt.NDArray[Any]],
        cells: dict[str, npt.NDArray[Any]],
        curves: dict[str, npt.NDArray[Any]],
        config: dict[str, Any],
        total_steps: int,
    ) -> None:
        super().__init__(rows)
        self.cells = Table(cells)
        self.curves = Table(curves)
        self.config = config
        self.total_steps = total_steps

    @classmethod
    def from_core(cls, d: dict[str, Any]) -> ComparisonResults:
        """The dict the native module returns."""
        return cls(d["rows"], d["cells"], d["curves"], d["config"], int(d["total_steps"]))

    @property
    def rows(self) -> Table:
        """The rows table (the object itself, as a plain :class:`Table`)."""
        return Table(self)

    def __reduce__(self) -> tuple[Any, ...]:
        return (
            ComparisonResults,
            (dict(self), dict(self.cells), dict(self.curves), self.config, self.total_steps),
        )

    def __repr__(self) -> str:
        return f"ComparisonResults({self.num_rows} subjects, {self.cells.num_rows} cells)"


def compare(
    learners: str | Sequence[str] = "all", **settings: Unpack[CompareSettings]
) -> ComparisonResults:
    """Learns every learner from ``runs`` seeds under one objective learning criterion, and
    tests Braitenberg and random with the same protocol (``khepera compare``; the paper's
    figures 25, 45 and 46). In parallel in Rust with the GIL released; Ctrl-C stops it at the
    end of the (subject, seed) cells being run.

    Every ``every`` learning moves, a frozen copy of the learner (no exploration, no learning)
    drives ``test_moves`` avoidance moves from each start pose of the arena; the learner has
    learned at the first test whose pooled L- is at most ``max_collisions``, whose pooled L+
    is at least ``min_positive`` and whose mean net forward distance per test run is at least
    ``min_travel`` times the Braitenberg vehicle's in the same test sessions. A cell stops there
    or after ``budget`` real moves ("never").

    Args:
        learners: ``"all"``, a comma-separated string, or a list of learner names
            (:func:`learner_names`).
        **settings: the keyword settings, ``CompareSettings`` of ``khepera_rl/_core.pyi``
            (``arena``, ``test_arena``, ``runs``, ``budget``, ``seed``, ``every``,
            ``test_moves``, ``max_collisions``, ``min_positive``, ``min_travel``, ``horizon``,
            ``curves``, the learners' readings, ``braitenberg_rounding``, the simulator's
            ``robot_model`` and noise, section 8's remedies and the ``recipe``): the settings
            of ``khepera compare``, named as its flags with ``_`` for ``-``, declared once with
            their defaults and ranges in ``khepera_lab::settings::CompareSettings`` (the same
            defaults as the flags', but ``curves=True``, and ``max_steps_per_move=50`` and
            ``seconds_per_move=0.4``, which have no flag). ``arena``,
            ``test_arena`` and ``forbid`` take a name or a path (``str`` or ``os.PathLike``);
            ``forbid``, ``reward`` and ``reflexes``, when given, replace the recipe's value of
            their remedy.
        L+, L-, G and the distance always count section 1.2's reinforcement.

    Raises:
        TypeError: a keyword that is not a setting of ``CompareSettings``.
        ConfigError: a setting out of its range or of the wrong type (the message names it), an
            unknown learner name, or a forbidden-sequence file that is not valid (the message
            names its line and field).
        ArenaError: the arena cannot be loaded.
    """
    return ComparisonResults.from_core(_core.compare(learners, **settings))


Policy = Callable[[npt.NDArray[np.float32]], Any]
"""A policy: maps a situation (float32 array of the 8 readings) to an action index (0-24) or
``(left, right)`` wheel speeds."""


def judge(
    policy: str | _core.Learner | Policy, **settings: Unpack[JudgeSettings]
) -> dict[str, Any]:
    """Runs the frozen test of :func:`compare`'s criterion on any policy: a test of
    ``test_moves`` avoidance moves from every start pose of the arena, in the sessions (seeds,
    start poses, step limits) that :func:`compare` tests a learner of seed ``seed`` in, and
    the criterion's verdict. The same numbers as :func:`compare` for the same policy and seed.

    Args:
        policy: a :class:`Learner` (a frozen clone from each start pose, as :func:`compare`
            tests it; in Rust), ``"braitenberg"`` or ``"random"`` (the references), or a
            callable mapping a situation to an action index or ``(left, right)`` speeds (called
            from Rust for every avoidance move, e.g. ``lambda s: model.predict(s,
            deterministic=True)[0]`` for a Stable-Baselines3 agent).
        **settings: the keyword settings, ``JudgeSettings`` of ``khepera_rl/_core.pyi``:
            ``arena`` (a name or a path), ``seed`` (of the cell whose test this is),
            ``test_moves``, ``max_collisions``, ``min_positive``, ``min_travel`` and
            ``max_steps_per_move``, as :func:`compare`'s (declared once in
            ``khepera_lab::settings::JudgeSettings``, with :func:`compare`'s defaults).

    Returns:
        ``passed``, ``runs`` (start poses), ``test_moves`` (pooled avoidance moves),
        ``positive``, ``negative``, ``encounters``, the pooled ``l_plus``, ``l_minus``, ``g``,
        ``distance_mm`` (per test run), ``reference_mm`` (the Braitenberg vehicle's in the same
        sessions), ``class`` (figure 47's behaviour class: ``forward``, ``backward``, ``small``
        or ``changes``), ``steps`` (control steps simulated) and the thresholds.

    Raises:
        TypeError: a keyword that is not a setting of ``JudgeSettings``.
        ConfigError: a setting out of its range or of the wrong type (the message names it), or
            an unknown reference name.
        InputError: the callable returned something that is not an action.
        Exception: whatever the callable raised (the test stops there).
    """
    return _core.judge(policy, **settings)
