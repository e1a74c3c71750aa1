"""Stubs of the native module ``khepera_rl._core`` (checked with mypy's stubtest)."""

import os
from collections.abc import Sequence
from typing import Any, final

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
        *,
        dyna_planning: str = "seen-pairs",
        cluster_forward: str = "one-fewer",
        cluster_motion: str = "wheel-signs",
        cluster_spread: str = "target",
        reflexes: str = "none",
        recipe: str = "paper",
        robot_model: str = "khepera1",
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
    def train(
        self,
        arena: _Place = ...,  # "a4"
        iterations: int | None = None,
        test_moves: int = 300,
        seed: int | None = None,
        max_steps_per_move: int = 50,
        record_trace: bool = False,
        test_arena: _Place | None = None,
        *,
        forbid: _Place = ...,  # "none"
        reward: str = "paper",
        recipe: str | None = None,
    ) -> RunResults: ...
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
    controller: str | Learner,
    *,
    arena: _Place = ...,  # "a4"
    seeds: list[int] | None = None,
    steps: int = 1000,
    iterations: int | None = None,
    test_moves: int = 300,
    max_steps_per_move: int = 50,
    record_trace: bool = False,
    dyna_planning: str = "seen-pairs",
    cluster_forward: str = "one-fewer",
    cluster_motion: str = "wheel-signs",
    cluster_spread: str = "target",
    braitenberg_rounding: str = "nearest",
    wheel_noise: float | None = None,
    sensor_gain_noise: float | None = None,
    sensor_offset_noise: float | None = None,
    forbid: _Place = ...,  # "none"
    reward: str = "paper",
    reflexes: str = "none",
    recipe: str = "paper",
    robot_model: str = "khepera1",
) -> dict[str, dict[str, npt.NDArray[Any]]]: ...
def compare(
    learners: str | Sequence[str] | None = None,
    *,
    arena: _Place = ...,  # "a4"
    test_arena: _Place | None = None,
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
    forbid: _Place = ...,  # "none"
    reward: str = "paper",
    reflexes: str = "none",
    recipe: str = "paper",
    robot_model: str = "khepera1",
) -> dict[str, Any]: ...
def judge(
    policy: Any,
    *,
    arena: _Place = ...,  # "a4"
    seed: int = 1,
    test_moves: int = 50,
    max_collisions: float = 0.02,
    min_positive: float = 0.05,
    min_travel: float = 0.5,
    max_steps_per_move: int = 50,
) -> dict[str, Any]: ...
