"""Stubs of the native module ``khepera_rl._core`` (checked with mypy's stubtest)."""

import os
from collections.abc import Sequence
from typing import Any, TypedDict, final, type_check_only

from typing_extensions import Unpack

from khepera_rl.results import RunResults

import numpy as np
import numpy.typing as npt

# An arena or file argument: a built-in name, or a path as text or any os.PathLike. Its
# defaults are not literals in the native signature: each is written in a comment.
_Place = str | os.PathLike[str]

__all__ = [
    "EnvCore",
    "VecEnvCore",
    "Learner",
    "learner_names",
    "paper_budget",
    "describe",
    "arena_names",
    "arena",
    "reinforce",
    "check_situation",
    "run",
    "compare",
    "judge",
    "settings_defaults",
    "action_table",
    "action_index",
    "action_command",
    "ACTIONS",
    "SENSORS",
    "__version__",
]

ACTIONS: int
SENSORS: int
__version__: str

_Obs = npt.NDArray[np.float32]

# The keyword settings of run, Learner.train, compare and judge: each set is
# khepera_lab::settings' type of the same name (crates/lab/src/settings/), which holds the
# defaults, the ranges and what each setting does; a keyword not in its set is a TypeError.
# The pieces several sets share are TypedDicts of their own, as they are flattened structs
# there. Type-checking only: the native module checks the keywords itself.

@type_check_only
class ReadingSettings(TypedDict, total=False):
    # The learners' readings of the text (docs/REPRODUCTION.md), as `khepera --dyna-planning`...
    dyna_planning: str  # "seen-pairs", "actions-stay" or "actions-like-real"
    cluster_forward: str  # "one-fewer" or "all-fewer"
    cluster_motion: str  # "wheel-signs" or "net-translation"
    cluster_spread: str  # "target" or "share"

@type_check_only
class LearnerSettings(ReadingSettings, total=False):
    reflexes: str | None  # "none" or "braitenberg"; None: the recipe's
    recipe: str  # "paper" or "forward"
    robot_model: str  # "khepera1" or "epuck"

@type_check_only
class SimSettings(TypedDict, total=False):
    robot_model: str  # "khepera1" (the paper's) or "epuck"
    # None: the robot model's noise.
    wheel_noise: float | None
    sensor_gain_noise: float | None
    sensor_offset_noise: float | None

@type_check_only
class RemedySettings(TypedDict, total=False):
    recipe: str  # "paper" or "forward"
    # Section 8's remedies; given, each replaces the recipe's; None: the recipe's.
    forbid: _Place | None  # "none", "shuttle" or a TOML file
    reward: str | None  # "paper", "forward" or "forward-escape"
    reflexes: str | None  # "none" or "braitenberg"

@type_check_only
class CriterionSettings(TypedDict, total=False):
    # The learning criterion's frozen test (T, and the thresholds within [0, 1]).
    test_moves: int
    max_collisions: float
    min_positive: float
    min_travel: float

@type_check_only
class TrainSettings(TypedDict, total=False):
    iterations: int | None  # None: the learner's paper budget
    test_moves: int
    max_steps_per_move: int

@type_check_only
class RunSettings(TrainSettings, ReadingSettings, SimSettings, RemedySettings, total=False):
    arena: _Place
    seeds: Sequence[int] | None  # None: 0 to 4
    steps: int
    record_trace: bool
    braitenberg_rounding: str  # "nearest" or "toward-zero"

@type_check_only
class LearnerTrainSettings(TrainSettings, total=False):
    arena: _Place
    test_arena: _Place | None
    seed: int | None  # None: the learner's
    record_trace: bool
    forbid: _Place | None
    reward: str | None
    recipe: str | None  # None: the learner's

@type_check_only
class CompareSettings(CriterionSettings, ReadingSettings, SimSettings, RemedySettings, total=False):
    arena: _Place
    test_arena: _Place | None
    runs: int
    budget: int
    seed: int
    every: int
    horizon: str  # "paper" or "budget"
    max_steps_per_move: int
    seconds_per_move: float
    curves: bool
    braitenberg_rounding: str

@type_check_only
class JudgeSettings(CriterionSettings, total=False):
    arena: _Place
    seed: int
    max_steps_per_move: int

@final
class EnvCore:
    def __new__(
        cls,
        arena: _Place = ...,  # "a4"
        step_mode: str = "avoidance",
        max_forward_steps: int = 200,
        random_start: bool = True,
        seed: int = 0,
        forbid: _Place = ...,  # "none"
        reward: str = "paper",
        robot_model: str = "khepera1",
    ) -> EnvCore: ...
    def reset(self, seed: int) -> tuple[_Obs, dict[str, Any]]: ...
    def step(self, action: int) -> tuple[_Obs, float, dict[str, Any]]: ...
    def step_continuous(self, left: float, right: float) -> tuple[_Obs, float, dict[str, Any]]: ...
    def copy(self) -> EnvCore: ...
    def pose(self) -> tuple[float, float, float]: ...
    def observation(self) -> _Obs: ...
    @property
    def arena_name(self) -> str: ...
    def render_rgb(self, width: int = 256) -> npt.NDArray[np.uint8]: ...
    def render_ansi(self, columns: int = 60) -> str: ...

_VecStep = tuple[
    npt.NDArray[np.float32],
    npt.NDArray[np.float64],
    npt.NDArray[np.bool_],
    npt.NDArray[np.bool_],
    dict[str, Any],
]

@final
class VecEnvCore:
    def __new__(
        cls,
        num_envs: int,
        arena: _Place = ...,  # "a4"
        step_mode: str = "avoidance",
        max_forward_steps: int = 200,
        random_start: bool = True,
        max_episode_steps: int = 500,
        parallel: bool | None = None,
        seed: int = 0,
        forbid: _Place = ...,  # "none"
        reward: str = "paper",
        robot_model: str = "khepera1",
        autoreset_mode: str = "NextStep",
        copy: bool = True,
    ) -> VecEnvCore: ...
    @property
    def num_envs(self) -> int: ...
    @property
    def parallel(self) -> bool: ...
    def set_next_seed(self, index: int, seed: int) -> None: ...
    @property
    def seeds_used(self) -> bool: ...
    def take_used_seeds(self) -> list[int]: ...
    def reset(
        self, seeds: npt.NDArray[np.uint64]
    ) -> tuple[npt.NDArray[np.float32], dict[str, Any]]: ...
    def reset_some(
        self, mask: npt.NDArray[np.bool_], seeds: npt.NDArray[np.uint64]
    ) -> tuple[npt.NDArray[np.float32], dict[str, Any]]: ...
    def step(self, actions: npt.NDArray[np.int64]) -> _VecStep: ...
    def step_continuous(self, actions: npt.NDArray[np.float32]) -> _VecStep: ...
    def rollout(self, actions: npt.NDArray[np.int64]) -> npt.NDArray[np.float64]: ...
    def render_rgb(self, index: int = 0, width: int = 256) -> npt.NDArray[np.uint8]: ...

_Situation = npt.ArrayLike

@final
class Learner:
    def __new__(
        cls,
        name: str,
        seed: int = 0,
        horizon: int | None = None,
        **settings: Unpack[LearnerSettings],
    ) -> Learner: ...
    @property
    def name(self) -> str: ...
    @property
    def robot_model(self) -> str: ...
    @property
    def iterations(self) -> int: ...
    @property
    def paper_budget(self) -> int: ...
    @property
    def seed(self) -> int: ...
    def memory(self) -> dict[str, Any]: ...
    # (left, right) for one situation, an (N, 2) int16 array for a batch.
    def act(self, situation: _Situation, explore: bool = False) -> Any: ...
    def act_index(self, situation: _Situation, explore: bool = False) -> Any: ...
    def assess(
        self, situation: _Situation, action: int | tuple[int, int]
    ) -> tuple[float, int] | None: ...
    def learn(
        self, situation: _Situation, action: int | tuple[int, int], reward: float, next: _Situation
    ) -> int: ...
    def train(self, **settings: Unpack[LearnerTrainSettings]) -> RunResults: ...
    def save(self, path: str | os.PathLike[str]) -> None: ...
    @staticmethod
    def load(
        path: str | os.PathLike[str],
        *,
        robot_model: str = "khepera1",
        allow_other_robot: bool = False,
    ) -> Learner: ...
    def to_bytes(self) -> bytes: ...
    @staticmethod
    def from_bytes(data: bytes, seed: int = 0, reflexes: str = "none") -> Learner: ...
    def copy(self) -> Learner: ...
    def __copy__(self) -> Learner: ...
    def __deepcopy__(self, _memo: Any) -> Learner: ...
    def __reduce__(self) -> tuple[Any, ...]: ...
    def q_table(self) -> npt.NDArray[np.float32] | None: ...
    # The 25 Q values of `situation` (tables, QCON, som-qvec's acting neurone), else None.
    def q_values(self, situation: _Situation) -> npt.NDArray[np.float32] | None: ...
    # `q` (256, 25) for the tables; `hidden`/`output` for the perceptrons; `neurons` (16, 11)
    # and `q` (16,) for som; `prototypes` (16, 8) and `q` (16, 25) for som-qvec.
    def weights(self) -> dict[str, npt.NDArray[np.float32]]: ...

def learner_names() -> list[str]: ...
def paper_budget(name: str) -> int: ...
def describe(name: str) -> str: ...
def arena_names() -> list[str]: ...
def arena(name: _Place) -> dict[str, Any]: ...
def reinforce(before: _Situation, after: _Situation) -> int: ...
def check_situation(situation: _Situation) -> None: ...
def action_table() -> npt.NDArray[np.int16]: ...
def action_index(left: int, right: int, *, nearest: bool = False) -> int: ...
def action_command(index: int) -> tuple[int, int]: ...
def run(
    controller: str | Learner, **settings: Unpack[RunSettings]
) -> dict[str, dict[str, npt.NDArray[Any]]]: ...
def compare(
    learners: str | Sequence[str] | None = None, **settings: Unpack[CompareSettings]
) -> dict[str, Any]: ...
def judge(policy: Any, **settings: Unpack[JudgeSettings]) -> dict[str, Any]: ...
def settings_defaults(function: str) -> dict[str, Any]: ...
