"""The comparison of every learner under one objective learning criterion, as tables of numpy
arrays (``dict`` subclasses that ``pandas.DataFrame`` loads)."""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
import numpy.typing as npt

from khepera_rl import _core
from khepera_rl.results import Table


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
    learners: str | Sequence[str] = "all",
    *,
    arena: str | os.PathLike[str] = "a4",
    test_arena: str | os.PathLike[str] | None = None,
    runs: int = 30,
    budget: int = 5000,
    seed: int = 1,
    every: int = 50,
    test_moves: int = 50,
    max_collisions: float = 0.02,
    min_positive: float = 0.05,
    min_travel: float = 0.5,
    horizon: str = "paper",
    max_steps_per_move: int = 50,
    seconds_per_move: float = 0.4,
    curves: bool = True,
    dyna_planning: str = "seen-pairs",
    cluster_forward: str = "one-fewer",
    cluster_motion: str = "wheel-signs",
    cluster_spread: str = "target",
    braitenberg_rounding: str = "nearest",
    wheel_noise: float | None = None,
    sensor_gain_noise: float | None = None,
    sensor_offset_noise: float | None = None,
    forbid: str | os.PathLike[str] = "none",
    reward: str = "paper",
    reflexes: str = "none",
    recipe: str = "paper",
    robot_model: str = "khepera1",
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
        arena: a built-in arena name (:func:`arena_names`) or a TOML file (a ``str`` or
            ``os.PathLike`` path).
        test_arena: test frozen in this arena instead (a name or a TOML file): the learners
            learn in ``arena``; the criterion's tests, the travel reference and the references'
            rows run from this arena's start poses. ``None``: the learning arena.
        runs: seeds per subject; run ``k`` uses seed ``seed + k``.
        budget: maximum real learning moves per cell.
        seed: the seed of the first run.
        every: real learning moves between two tests (E).
        test_moves: avoidance moves of a test from each start pose (T).
        max_collisions: a test passes only if its L- is at most this (within [0, 1]).
        min_positive: a test passes only if its L+ is at least this (within [0, 1]).
        min_travel: a test passes only if its mean net forward distance per run (signed
            odometry along the heading; a shuttle scores about 0) is at least this share of the
            Braitenberg vehicle's in the same tests (within [0, 1]; 0 drops the requirement).
        horizon: where a learner's exploration fades to zero: ``"paper"`` (at its paper budget,
            :func:`paper_budget`) or ``"budget"`` (at ``budget``, for every learner).
        max_steps_per_move: a phase gives up after this many control steps per avoidance move.
        seconds_per_move: robot seconds per real move, for ``learning_time_s`` (the paper: 0.4).
        curves: keep the learning curves (``curves`` is empty without).
        dyna_planning: Dyna-Q's hypothetical experiences: ``"seen-pairs"`` (replayed seen
            pairs), ``"actions-stay"`` or ``"actions-like-real"`` (distinct actions tried in the
            real move's situation; an unseen pair gets reward 0 and stays in the situation, or
            leads where the real move led). As ``khepera compare --dyna-planning``.
        cluster_forward: clustering's forward clusters: ``"one-fewer"`` (one obstacle fewer) or
            ``"all-fewer"`` (any number fewer).
        cluster_motion: which actions have clusters: ``"wheel-signs"`` or ``"net-translation"``
            (only spins on the spot are rotations).
        braitenberg_rounding: the Braitenberg reference's rounding of its speeds:
            ``"nearest"`` or ``"toward-zero"``.
        wheel_noise: each wheel's speed is multiplied by U(1 - f, 1 + f) (default 0.05).
        sensor_gain_noise: each reading is multiplied by U(1 - f, 1 + f) (default 0.05).
        sensor_offset_noise: then U(-f, f) is added (default 0.002).
        forbid: section 8's forbidden sequences of avoidance moves, each completing move
            reinforced -1: ``"none"``, ``"shuttle"`` (forward then backward or the reverse) or
            the path of a TOML file (as ``khepera compare --forbid``).
        reward: ``"paper"`` (section 1.2) or ``"forward"`` (an avoiding move that backs the
            robot gets 0 instead of +1).
        reflexes: ``"none"`` or ``"braitenberg"``: figure 3's vehicle acts wherever the learner's
            memory holds nothing for the situation and is learned in one step (figure 48).
        recipe: ``"paper"`` (the paper's learning) or ``"forward"`` (``forbid="shuttle"``,
            ``reward="forward-escape"``, ``reflexes="braitenberg"``, as ``khepera compare
            --recipe forward``); ``forbid``, ``reward`` or ``reflexes`` not at the paper's
            value replaces the recipe's value of that remedy.
        robot_model: ``"khepera1"`` (the paper's) or ``"epuck"``: the simulated robot and its
            Braitenberg vehicle's weights, as ``--robot-model``.
        L+, L-, G and the distance always count section 1.2's reinforcement.

    Raises:
        ConfigError: a setting out of its range, an unknown learner name, or a forbidden-sequence
            file that is not valid (the message names its line and field).
        ArenaError: the arena cannot be loaded.
    """
    return ComparisonResults.from_core(
        _core.compare(
            learners,
            arena=arena,
            test_arena=test_arena,
            runs=runs,
            budget=budget,
            seed=seed,
            every=every,
            test_moves=test_moves,
            max_collisions=max_collisions,
            min_positive=min_positive,
            min_travel=min_travel,
            horizon=horizon,
            max_steps_per_move=max_steps_per_move,
            seconds_per_move=seconds_per_move,
            curves=curves,
            dyna_planning=dyna_planning,
            cluster_forward=cluster_forward,
            cluster_motion=cluster_motion,
            cluster_spread=cluster_spread,
            braitenberg_rounding=braitenberg_rounding,
            wheel_noise=wheel_noise,
            sensor_gain_noise=sensor_gain_noise,
            sensor_offset_noise=sensor_offset_noise,
            forbid=forbid,
            reward=reward,
            reflexes=reflexes,
            recipe=recipe,
            robot_model=robot_model,
        )
    )


Policy = Callable[[npt.NDArray[np.float32]], Any]
"""A policy: maps a situation (float32 array of the 8 readings) to an action index (0-24) or
``(left, right)`` wheel speeds."""


def judge(
    policy: str | _core.Learner | Policy,
    *,
    arena: str | os.PathLike[str] = "a4",
    seed: int = 1,
    test_moves: int = 50,
    max_collisions: float = 0.02,
    min_positive: float = 0.05,
    min_travel: float = 0.5,
    max_steps_per_move: int = 50,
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
        arena: a built-in arena name (:func:`arena_names`) or a TOML file (a ``str`` or
            ``os.PathLike`` path).
        seed: the seed of the cell whose test this is.
        test_moves: avoidance moves from each start pose (T).
        max_collisions: the test passes only if its pooled L- is at most this.
        min_positive: the test passes only if its pooled L+ is at least this.
        min_travel: the test passes only if its mean net forward distance per run is at least
            this share of the Braitenberg vehicle's in the same sessions (0: not asked).
        max_steps_per_move: a test run gives up after this many control steps per move.

    Returns:
        ``passed``, ``runs`` (start poses), ``test_moves`` (pooled avoidance moves),
        ``positive``, ``negative``, ``encounters``, the pooled ``l_plus``, ``l_minus``, ``g``,
        ``distance_mm`` (per test run), ``reference_mm`` (the Braitenberg vehicle's in the same
        sessions), ``class`` (figure 47's behaviour class: ``forward``, ``backward``, ``small``
        or ``changes``), ``steps`` (control steps simulated) and the thresholds.

    Raises:
        ConfigError: a setting out of its range, or an unknown reference name.
        InputError: the callable returned something that is not an action.
        Exception: whatever the callable raised (the test stops there).
    """
    return _core.judge(
        policy,
        arena=arena,
        seed=seed,
        test_moves=test_moves,
        max_collisions=max_collisions,
        min_positive=min_positive,
        min_travel=min_travel,
        max_steps_per_move=max_steps_per_move,
    )
