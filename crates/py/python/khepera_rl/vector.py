"""The vector environment: N simulated robots stepped together in Rust."""

from __future__ import annotations

from typing import Any

import numpy as np
import numpy.typing as npt
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from khepera_rl import _core
from khepera_rl._core import ConfigError
from khepera_rl.env import ActionType, StepMode, action_space, check_length, observation_space


class KheperaAvoidVectorEnv(VectorEnv[npt.NDArray[np.float32], npt.NDArray[Any], npt.NDArray[Any]]):
    """``num_envs`` copies of :class:`~khepera_rl.KheperaAvoidEnv` stepped in one Rust call with
    the GIL released (in parallel over the cores from 64 environments on: below that a step is too short for threads to pay).

    Same spaces, rewards and arguments as the single environment (``render_mode`` may only be
    ``None`` or ``"rgb_array"``; ``parallel`` forces the parallel stepping on or off). Episodes
    are truncated after ``max_episode_steps`` steps and reset on the following step, which
    returns the new first observation with reward 0 (Gymnasium's ``NEXT_STEP`` autoreset).
    ``reset(seed=s)`` seeds environment ``i`` with ``s + i``; the seeds of later episodes
    follow from it.
    """

    metadata = {"render_modes": ["rgb_array"], "autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(
        self,
        num_envs: int = 16,
        render_mode: str | None = None,
        arena: str = "a4",
        step_mode: StepMode = "avoidance",
        action_type: ActionType = "discrete",
        max_episode_steps: int = 500,
        max_forward_steps: int = 200,
        random_start: bool = True,
        render_width: int = 256,
        parallel: bool | None = None,
    ) -> None:
        if render_mode not in (None, "rgb_array"):
            raise ConfigError(f"render_mode must be None or 'rgb_array', not {render_mode!r}")
        self.num_envs = check_length("num_envs", num_envs)
        self.render_mode = render_mode
        self.render_width = check_length("render_width", render_width, 16)
        self.single_observation_space = observation_space()
        self.single_action_space = action_space(action_type)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self._continuous = action_type == "continuous"
        self._core = _core.VecEnvCore(
            self.num_envs,
            arena,
            step_mode,
            check_length("max_forward_steps", max_forward_steps, 0),
            bool(random_start),
            check_length("max_episode_steps", max_episode_steps),
            parallel,
        )

    def reset(
        self,
        *,
        seed: int | list[int | None] | None = None,
        options: dict[str, Any] | None = None,
    ) -> tuple[npt.NDArray[np.float32], dict[str, Any]]:
        if isinstance(seed, list):
            seed = seed[0] if seed else None
        super().reset(seed=seed)
        base = int(self.np_random.integers(0, 2**63 - 1)) if seed is None else int(seed)
        return self._core.reset(base), {}

    def step(
        self, actions: npt.NDArray[Any]
    ) -> tuple[
        npt.NDArray[np.float32],
        npt.NDArray[np.float32],
        npt.NDArray[np.bool_],
        npt.NDArray[np.bool_],
        dict[str, Any],
    ]:
        if self._continuous:
            a = np.ascontiguousarray(actions, dtype=np.float32).reshape(self.num_envs, 2)
            return self._core.step_continuous(a)
        return self._core.step(np.ascontiguousarray(actions, dtype=np.int64).reshape(-1))

    def render(self) -> tuple[npt.NDArray[np.uint8], ...] | None:
        if self.render_mode != "rgb_array":
            return None
        return tuple(self._core.render_rgb(i, self.render_width) for i in range(self.num_envs))
