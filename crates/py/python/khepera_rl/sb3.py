"""The vector environment as a Stable-Baselines3 ``VecEnv`` (the ``baselines`` extra).

:class:`KheperaVecEnv` steps its ``num_envs`` robots together in Rust, as
:class:`~khepera_rl.KheperaAvoidVectorEnv` does, and speaks SB3's vector API: ``reset()``
returns the observations only, ``step`` returns ``(obs, rewards, dones, infos)`` with float32
rewards, ``dones`` = terminated or truncated, one info dict per environment (the single
environment's keys, ``TimeLimit.truncated``, and ``terminal_observation`` when an episode
ends) and the environment already reset, as SB3's ``DummyVecEnv`` does.

Stable-Baselines3 is imported by this module only: ``import khepera_rl`` does not need it.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import gymnasium as gym
import numpy as np
import numpy.typing as npt
from gymnasium.vector import AutoresetMode
from stable_baselines3.common.vec_env import VecEnv
from stable_baselines3.common.vec_env.base_vec_env import (
    VecEnvIndices,
    VecEnvObs,
    VecEnvStepReturn,
)

from khepera_rl.errors import ConfigError
from khepera_rl.vector import KheperaAvoidVectorEnv

if TYPE_CHECKING:
    from typing_extensions import Unpack

    from khepera_rl.vector import VectorEnvOptions

__all__ = ["KheperaVecEnv"]


def _per_env(info: dict[str, Any], n: int) -> list[dict[str, Any]]:
    """Gymnasium's vector info (arrays with ``_key`` masks) as one dict per environment, each
    with the keys its environment reported."""
    out: list[dict[str, Any]] = [{} for _ in range(n)]
    # Keys reported by the same environments share one mask array (every all-true mask is
    # one array): each mask's indices are found once.
    where: dict[int, list[int]] = {}
    for key, value in info.items():
        if key.startswith("_") or key in ("final_obs", "final_info"):
            continue
        mask = info[f"_{key}"]
        indices = where.get(id(mask))
        if indices is None:
            indices = where[id(mask)] = np.flatnonzero(mask).tolist()
        rows = list(value) if value.ndim > 1 else value.tolist()
        if len(indices) == n:
            for env, row in zip(out, rows, strict=True):
                env[key] = row
        else:
            for i in indices:
                out[i][key] = rows[i]
    return out


class KheperaVecEnv(VecEnv):
    """``num_envs`` Khepera robots stepped together in Rust, as a Stable-Baselines3 ``VecEnv``.

    The keywords are :class:`~khepera_rl.KheperaAvoidVectorEnv`'s (``max_episode_steps``
    500 by default, as the registered environment's time limit). Episodes end by truncation
    only; the environment that ended is reset within the step (Gymnasium's ``SAME_STEP``), its
    last observation in ``infos[i]["terminal_observation"]`` and the new episode's first info
    in ``reset_infos[i]``. Seeds set with :meth:`seed` take effect at the next :meth:`reset`,
    environment ``i`` seeded as a single environment ``reset(seed=seed + i)``.

    Wrap it in SB3's ``VecMonitor`` for the episode statistics SB3 logs.
    """

    def __init__(self, num_envs: int = 16, **options: Unpack[VectorEnvOptions]) -> None:
        self.venv = KheperaAvoidVectorEnv(
            num_envs, **options, autoreset_mode=AutoresetMode.SAME_STEP
        )
        self._actions: npt.NDArray[Any] | None = None
        super().__init__(
            self.venv.num_envs,
            self.venv.single_observation_space,
            self.venv.single_action_space,
        )

    def reset(self) -> VecEnvObs:
        if any(self._options):
            raise ConfigError(
                "KheperaVecEnv takes no reset options (the arena and start are constructor "
                f"arguments), got {self._options}"
            )
        seeds = None if all(s is None for s in self._seeds) else list(self._seeds)
        obs, info = self.venv.reset(seed=seeds)
        self.reset_infos = _per_env(info, self.num_envs)
        self._reset_seeds()
        self._reset_options()
        return obs

    def step_async(self, actions: npt.NDArray[Any]) -> None:
        self._actions = actions

    def step_wait(self) -> VecEnvStepReturn:
        if self._actions is None:
            raise ConfigError("step_wait() needs a step_async(actions) before it")
        actions, self._actions = self._actions, None
        if isinstance(self.action_space, gym.spaces.Discrete):
            actions = np.asarray(actions).reshape(self.num_envs)
        obs, rewards, terminated, truncated, info = self.venv.step(actions)
        infos = _per_env(info, self.num_envs)
        dones = terminated | truncated
        if dones.any():
            ended = _per_env(info["final_info"], self.num_envs)
            for i in np.flatnonzero(dones).tolist():
                self.reset_infos[i] = infos[i]
                infos[i] = ended[i]
                infos[i]["terminal_observation"] = info["final_obs"][i]
        for env, done, ended in zip(infos, truncated.tolist(), terminated.tolist(), strict=True):
            env["TimeLimit.truncated"] = done and not ended
        return obs, rewards.astype(np.float32), dones, infos

    def close(self) -> None:
        self.venv.close()

    def get_images(self) -> Sequence[npt.NDArray[Any] | None]:
        frames = self.venv.render()
        if frames is None:
            return [None] * self.num_envs
        return list(frames)

    def _indices(self, indices: VecEnvIndices) -> list[int]:
        return list(self._get_indices(indices))

    def get_attr(self, attr_name: str, indices: VecEnvIndices = None) -> list[Any]:
        """The attribute of the vector environment (shared by every robot), once per index."""
        value = getattr(self.venv, attr_name)
        return [value] * len(self._indices(indices))

    def set_attr(self, attr_name: str, value: Any, indices: VecEnvIndices = None) -> None:
        """Sets an attribute of the vector environment: of every robot at once."""
        if self._indices(indices) != list(range(self.num_envs)):
            raise ConfigError(
                "the robots share one vector environment: set_attr sets an attribute of all "
                "of them (indices=None)"
            )
        setattr(self.venv, attr_name, value)

    def env_method(
        self,
        method_name: str,
        *method_args: Any,
        indices: VecEnvIndices = None,
        **method_kwargs: Any,
    ) -> list[Any]:
        """Calls a method of the vector environment once; its result for each index."""
        result = getattr(self.venv, method_name)(*method_args, **method_kwargs)
        return [result] * len(self._indices(indices))

    def env_is_wrapped(
        self, wrapper_class: type[gym.Wrapper[Any, Any, Any, Any]], indices: VecEnvIndices = None
    ) -> list[bool]:
        """No robot is wrapped by a Gymnasium wrapper: they are stepped in Rust."""
        return [False] * len(self._indices(indices))

