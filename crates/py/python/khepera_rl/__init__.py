"""khepera_rl: Touzet's *Neural reinforcement learning for behaviour synthesis* on a
simulated Khepera robot, with the simulator and the paper's learners in Rust.

- :class:`KheperaAvoidEnv` (``gymnasium.make("khepera_rl/KheperaAvoid-v0")``) and its vector
  version :class:`KheperaAvoidVectorEnv` (``gymnasium.make_vec(..., num_envs=16)``);
- :class:`Learner`: every learner of the paper by name (``qtable hamming1 hamming2 cluster dyna
  qcon mlp som som-qvec``), with the CLI's model files and its Q table or weights as numpy arrays;
- :func:`run`: runs of the fixed controllers, or training of a learner over several seeds, as
  plain dicts of numpy arrays for pandas;
- :func:`compare`: every learner under one objective learning criterion (figures 25, 45 and
  46), with Braitenberg and random as references, as plain dicts of numpy arrays for pandas;
- the exception tree rooted at :class:`KheperaError`.
"""

from __future__ import annotations

from gymnasium.envs.registration import register, registry

from khepera_rl import _core
from khepera_rl._core import (
    ACTIONS,
    SENSORS,
    ArenaError,
    ConfigError,
    InputError,
    IoError,
    KheperaError,
    Learner,
    ModelError,
    PlotError,
    __version__,
    action_table,
    arena,
    arena_names,
    check_situation,
    describe,
    learner_names,
    paper_budget,
    reinforce,
)
from khepera_rl.comparison import ComparisonResults, compare
from khepera_rl.env import KheperaAvoidEnv
from khepera_rl.results import RunResults, run
from khepera_rl.vector import KheperaAvoidVectorEnv

ENV_ID = "khepera_rl/KheperaAvoid-v0"
"""The Gymnasium id of :class:`KheperaAvoidEnv`."""

if ENV_ID not in registry:
    register(
        id=ENV_ID,
        entry_point="khepera_rl.env:KheperaAvoidEnv",
        vector_entry_point="khepera_rl.vector:KheperaAvoidVectorEnv",
    )

__all__ = [
    "ACTIONS",
    "ENV_ID",
    "SENSORS",
    "ArenaError",
    "ComparisonResults",
    "ConfigError",
    "InputError",
    "IoError",
    "KheperaAvoidEnv",
    "KheperaAvoidVectorEnv",
    "KheperaError",
    "Learner",
    "ModelError",
    "PlotError",
    "RunResults",
    "__version__",
    "_core",
    "action_table",
    "arena",
    "arena_names",
    "check_situation",
    "compare",
    "describe",
    "learner_names",
    "paper_budget",
    "reinforce",
    "run",
]
