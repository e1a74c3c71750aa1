"""Stable-Baselines3 agents under the paper's learned criterion: DQN, PPO and A2C learn the
avoidance environment and are stopped, like the paper's learners in :func:`khepera_rl.compare`,
at the first frozen test that passes the criterion (:func:`khepera_rl.judge`).

Needs the ``baselines`` extra (``pip install "khepera_rl[baselines]"``: stable-baselines3 and
torch); the rest of the package does not.

The protocol, fixed before any agent was run:

- the environment is ``KheperaAvoid-v0`` in the arena, ``step_mode="avoidance"`` (one step is
  one avoidance move, the paper's learning move), fixed start poses (``random_start=False``,
  the start drawn from the seed, as a learner's session starts), and one episode as long as the
  budget (``max_episode_steps=budget``): the paper's learners also learn in one continuous run;
- every ``every`` moves the current policy, deterministic (``predict(...,
  deterministic=True)``: no exploration) and not learning, is tested by :func:`judge` with the
  cell's seed; the agent has learned at the first passing test, and stops there or at the
  budget ("never");
- the cell's fields are :func:`khepera_rl.compare`'s: ``moves_to_learn``, ``updates``
  (gradient steps), ``memory`` (the number of parameters of the network that acts: DQN's
  Q-network without its target copy, PPO's and A2C's shared actor-critic), the pooled L+, L-,
  G and distance of the passing (or last) test, ``steps`` (control steps of learning and
  tests);
- the hyper-parameters are SB3's defaults except where they do not fit a 5,000-move budget
  (:data:`HYPERPARAMETERS` says which and why); the CPU device, one torch thread per process
  (so that a seed gives the same numbers whatever the machine's cores).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from khepera_rl import _core
from khepera_rl.comparison import ComparisonResults, judge
from khepera_rl.errors import ConfigError

AGENTS = ("dqn", "ppo", "a2c")
"""The Stable-Baselines3 algorithms: their names in a table are ``sb3-dqn``, ``sb3-ppo``,
``sb3-a2c``."""

HYPERPARAMETERS: dict[str, dict[str, Any]] = {
    # SB3's default target_update_interval (10,000 steps) exceeds the 5,000-move budget: the
    # target network would never be updated. 250 gives 20 updates within the budget. The
    # replay buffer is cut from 1e6 to the budget, which changes nothing (it never fills).
    "dqn": {"target_update_interval": 250, "buffer_size": 5_000},
    # SB3's default n_steps (2,048) leaves two policy updates in 5,000 moves, so most tests
    # would judge the initial policy. 256 gives 19 updates; batch_size 64 divides it.
    "ppo": {"n_steps": 256, "batch_size": 64},
    # A2C's defaults (n_steps 5) update every 5 moves: sane for the budget, unchanged.
    "a2c": {},
}
"""What differs from SB3's defaults for each agent, and why (the comments above). Everything
else (learning rates, network size [64, 64], discount 0.99, exploration schedule) is SB3's."""


def _compare_default(name: str) -> Any:
    """:func:`compare`'s default of the setting ``name`` (declared once, in
    ``khepera_lab::settings``); a 32-bit float as the shortest decimal that reads back to it."""
    value = _core.settings_defaults("compare")[name]
    return float(str(np.float32(value))) if isinstance(value, float) else value


@dataclass(frozen=True)
class AgentConfig:
    """One agent's learning protocol (the criterion's settings and their defaults are
    :func:`compare`'s)."""

    algorithm: str
    arena: str = _compare_default("arena")
    budget: int = _compare_default("budget")
    every: int = _compare_default("every")
    test_moves: int = _compare_default("test_moves")
    max_collisions: float = _compare_default("max_collisions")
    min_positive: float = _compare_default("min_positive")
    min_travel: float = _compare_default("min_travel")
    max_steps_per_move: int = _compare_default("max_steps_per_move")
    seconds_per_move: float = _compare_default("seconds_per_move")
    overrides: dict[str, Any] = field(default_factory=dict)

    @property
    def name(self) -> str:
        """The agent's name in a table."""
        return f"sb3-{self.algorithm}"


def _algorithm(name: str) -> Any:
    try:
        import stable_baselines3 as sb3
    except ImportError as e:  # pragma: no cover - depends on the installation
        raise ImportError(
            'khepera_rl.baselines needs the baselines extra: pip install "khepera_rl[baselines]"'
        ) from e
    classes = {"dqn": sb3.DQN, "ppo": sb3.PPO, "a2c": sb3.A2C}
    if name not in classes:
        raise ConfigError(f"unknown agent {name!r} (agents: {', '.join(AGENTS)})")
    return classes[name]


def _acting_parameters(model: Any) -> int:
    """The parameters of the network that acts (DQN: without its target network)."""
    net = model.q_net if hasattr(model, "q_net") else model.policy
    return int(sum(p.numel() for p in net.parameters()))


def agent_cell(config: AgentConfig, seed: int) -> dict[str, Any]:
    """Trains one agent from ``seed`` under the criterion; returns its cell, with the fields
    of :func:`khepera_rl.compare`'s ``cells`` table.

    Args:
        config: the agent and the protocol.
        seed: the seed of the agent (SB3's ``seed``: torch, numpy, the environment) and of the
            criterion's tests, as a learner's cell of that seed.

    Returns:
        A dict of one cell: ``learner``, ``kind`` (``agent``), ``seed``, ``moves_to_learn``
        (NaN if never), ``learned``, ``learning_time_s``, ``moves``, ``updates``, ``memory``,
        ``memory_is_table`` (False), ``tests``, ``passed``, ``l_plus``, ``l_minus``, ``g``,
        ``distance_mm``, ``reference_mm``, ``class``, ``test_moves``, ``steps``.
    """
    import gymnasium as gym
    import torch
    from stable_baselines3.common.callbacks import BaseCallback

    algorithm = _algorithm(config.algorithm)
    torch.set_num_threads(1)
    env = gym.make(
        "khepera_rl/KheperaAvoid-v0",
        arena=config.arena,
        random_start=False,
        max_episode_steps=config.budget,
    )
    params = {**HYPERPARAMETERS[config.algorithm], **config.overrides}
    model = algorithm("MlpPolicy", env, seed=seed, device="cpu", verbose=0, **params)

    test_steps = 0

    def test() -> dict[str, Any]:
        nonlocal test_steps
        out = judge(
            lambda s: int(model.predict(s, deterministic=True)[0]),
            arena=config.arena,
            seed=seed,
            test_moves=config.test_moves,
            max_collisions=config.max_collisions,
            min_positive=config.min_positive,
            min_travel=config.min_travel,
            max_steps_per_move=config.max_steps_per_move,
        )
        test_steps += int(out["steps"])
        return out

    class Criterion(BaseCallback):
        """Tests the frozen policy every ``every`` moves; stops at the first pass."""

        def __init__(self) -> None:
            super().__init__()
            self.tests = 0
            self.last: dict[str, Any] | None = None
            self.learned_at: int | None = None
            self.learning_steps = 0

        def _on_step(self) -> bool:
            info = self.locals["infos"][0]
            self.learning_steps += 1 + int(info.get("forward_steps", 0))
            if self.num_timesteps % config.every != 0:
                return True
            self.tests += 1
            self.last = test()
            if self.last["passed"]:
                self.learned_at = self.num_timesteps
                return False
            return True

    criterion = Criterion()
    model.learn(total_timesteps=config.budget, callback=criterion)
    moves = int(model.num_timesteps)
    if criterion.last is None or (criterion.learned_at is None and moves % config.every != 0):
        # The budget ended between two tests: the final test is at the end, as for a learner.
        criterion.tests += 1
        criterion.last = test()
        if criterion.last["passed"]:
            criterion.learned_at = moves
    after = criterion.last
    learned_at = criterion.learned_at
    learned = learned_at is not None
    env.close()
    return {
        "subject": config.name,
        "kind": "agent",
        "seed": seed,
        "moves_to_learn": math.nan if learned_at is None else float(learned_at),
        "learned": learned,
        "learning_time_s": (
            math.nan if learned_at is None else learned_at * config.seconds_per_move
        ),
        "moves": moves,
        "updates": int(getattr(model, "_n_updates", 0)),
        "memory_kind": "connections",
        "memory": float(_acting_parameters(model)),
        "memory_is_table": False,
        "tests": criterion.tests,
        "passed": bool(after["passed"]),
        "l_plus": after["l_plus"],
        "l_minus": after["l_minus"],
        "g": after["g"],
        "distance_mm_per_run": after["distance_mm"],
        "reference_mm_per_run": after["reference_mm"],
        "class": after["class"],
        "test_moves": after["test_moves"],
        "steps": criterion.learning_steps + test_steps,
    }


def quantile(values: Sequence[float], p: float) -> float:
    """The ``p``-quantile with NaN (never learned) counted as +inf, by linear interpolation
    (type 7), exactly as :func:`khepera_rl.compare`'s rows compute it; inf means "never"."""
    ordered = sorted(math.inf if math.isnan(v) else v for v in values)
    if not ordered:
        return math.nan
    h = (len(ordered) - 1) * min(max(p, 0.0), 1.0)
    lo, hi = math.floor(h), math.ceil(h)
    a, b = ordered[lo], ordered[hi]
    return a if h == lo or a == b else a + (h - lo) * (b - a)


def _mean_std(values: Sequence[float]) -> tuple[float, float]:
    """The mean and sample standard deviation (0 for one value; both 0 for none), summed in
    order as :func:`khepera_rl.compare`'s rows sum them."""
    if not values:
        return 0.0, 0.0
    mean = sum(values) / len(values)
    if len(values) < 2:
        return mean, 0.0
    return mean, math.sqrt(sum((v - mean) * (v - mean) for v in values) / (len(values) - 1))


def _held(value: Any) -> float:
    """A cell's indicator as the 32-bit float the Rust core holds and computes ``compare``'s
    rows from (the tables show it as its shortest decimal, which reads back to that float)."""
    return float(np.float32(value))


def summarize(
    cells: Sequence[dict[str, Any]],
    *,
    seconds_per_move: float = _compare_default("seconds_per_move"),
) -> dict[str, Any]:
    """One row of :func:`khepera_rl.compare`'s ``rows`` table from one subject's cells, by
    its rules: quartiles of the moves to learn (never as +inf); ``share_never`` the share of
    cells that never learned (for a reference: whose test fails the criterion); ``updates`` the
    median over the cells that learned (NaN if none did); ``memory`` the median over the cells
    that learned, or over every cell if none did (NaN for a reference);
    ``learning_time_s`` the median moves times ``seconds_per_move``; the after-learning means
    and sample standard deviations over every cell. ``speed_up`` is not a row's own:
    :func:`khepera_rl.sweep.sweep` adds it."""
    moves = [float(c["moves_to_learn"]) for c in cells]
    learned = [c for c in cells if c["learned"]]
    reference = cells[0]["kind"] == "reference"
    median = quantile(moves, 0.5)

    def memories(of: Sequence[dict[str, Any]]) -> list[float]:
        return [_held(c["memory"]) for c in of if not math.isnan(float(c["memory"]))]

    memory = memories(learned if learned else cells)
    row: dict[str, Any] = {
        "learner": cells[0]["subject"],
        "kind": cells[0]["kind"],
        "runs": len(cells),
        "median": median,
        "q1": quantile(moves, 0.25),
        "q3": quantile(moves, 0.75),
        "share_never": (
            sum(1 for c in cells if not c["passed"]) if reference
            else sum(1 for c in cells if not c["learned"])
        ) / len(cells),
        "learning_time_s": median * seconds_per_move if math.isfinite(median) else math.inf,
        "updates": quantile([float(c["updates"]) for c in learned], 0.5) if learned else math.nan,
        "memory": quantile(memory, 0.5) if memory else math.nan,
        "memory_is_table": next(
            (bool(c["memory_is_table"]) for c in cells if not math.isnan(float(c["memory"]))),
            False,
        ),
    }
    for key, column in (
        ("l_plus", "l_plus"),
        ("l_minus", "l_minus"),
        ("g", "g"),
        ("distance_mm", "distance_mm_per_run"),
        ("reference_mm", "reference_mm_per_run"),
    ):
        row[f"{key}_mean"], row[f"{key}_std"] = _mean_std([_held(c[column]) for c in cells])
    for name in ("forward", "backward", "small", "changes"):
        row[f"class_{name}"] = sum(1 for c in cells if c["class"] == name)
    return row


def compare_agents(
    agents: Sequence[str] = ("dqn", "ppo"),
    *,
    runs: int = 30,
    seed: int = 1,
    backend: str = "local",
    address: str | None = None,
    **protocol: Any,
) -> ComparisonResults:
    """Trains every agent from ``runs`` seeds (``seed``, ``seed + 1``, ...) under the criterion,
    in this process (``backend="local"``) or on Ray (``backend="ray"``, see
    :func:`khepera_rl.sweep.sweep`); returns a :class:`ComparisonResults` whose rows and cells
    have :func:`khepera_rl.compare`'s fields (no curves).

    Args:
        agents: names from :data:`AGENTS`.
        runs: seeds per agent.
        seed: the first seed.
        backend: ``"local"`` or ``"ray"``.
        address: a Ray cluster's address (``backend="ray"``; default: ``RAY_ADDRESS`` or a
            local Ray started in-process).
        **protocol: :class:`AgentConfig` fields (``budget``, ``every``, ``test_moves``,
            ``arena``, ...).
    """
    from khepera_rl.sweep import SweepCell, sweep

    cells = [
        SweepCell(f"sb3-{a}", s, protocol) for a in agents for s in range(seed, seed + runs)
    ]
    return sweep(cells, backend=backend, address=address)


__all__ = [
    "AGENTS",
    "HYPERPARAMETERS",
    "AgentConfig",
    "agent_cell",
    "compare_agents",
    "quantile",
    "summarize",
]
