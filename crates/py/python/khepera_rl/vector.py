"""The vector environment: N simulated robots stepped together in Rust."""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from typing import Any, TypedDict, cast

import gymnasium as gym
import numpy as np
import numpy.typing as npt
from gymnasium.error import ResetNeeded
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from khepera_rl import _core
from khepera_rl.env import (
    ActionType,
    StepMode,
    action_space,
    check_length,
    observation_space,
    place,
    reject_options,
)
from khepera_rl.errors import ConfigError, InputError

def _reset_mask(mask: Any, n: int) -> npt.NDArray[np.bool_]:
    """``options["reset_mask"]``, checked as ``sync`` checks it."""
    if not isinstance(mask, np.ndarray) or mask.shape != (n,) or mask.dtype != np.bool_:
        raise ConfigError(
            f"options['reset_mask'] must be a numpy bool array of shape ({n},), not {mask!r}"
        )
    if not mask.any():
        raise ConfigError("options['reset_mask'] must hold at least one True value")
    return mask.copy()


class VectorEnvOptions(TypedDict, total=False):
    """The keywords of :class:`KheperaAvoidVectorEnv` that its adapters pass on unchanged
    (:class:`khepera_rl.sb3.KheperaVecEnv`): all but ``num_envs``, ``autoreset_mode`` and
    ``copy``, which an adapter sets itself. Their defaults are the constructor's."""

    render_mode: str | None
    arena: str | os.PathLike[str]
    step_mode: StepMode
    action_type: ActionType
    max_episode_steps: int
    max_forward_steps: int
    random_start: bool
    render_width: int
    parallel: bool | None
    forbid: str | os.PathLike[str]
    reward: str
    robot_model: str


class KheperaAvoidVectorEnv(VectorEnv[npt.NDArray[np.float32], npt.NDArray[Any], npt.NDArray[Any]]):
    """``num_envs`` copies of :class:`~khepera_rl.KheperaAvoidEnv` stepped in one Rust call with
    the GIL released (split over rayon's threads from 64 environments on: below that, on the
    loaded two-core machine of docs/PERFORMANCE.md, a second thread did not reliably pay).

    It behaves as ``gymnasium.make_vec(ENV_ID, num_envs, vectorization_mode="sync")`` does,
    value for value: the same spaces and rewards (float64), episodes truncated after
    ``max_episode_steps`` steps and reset on the following step, which returns the new first
    observation with reward 0 (Gymnasium's ``NEXT_STEP`` autoreset), the single environment's
    info keys with Gymnasium's ``_key`` masks, and the same seeding: ``reset(seed=s)`` seeds
    environment ``i`` with ``s + i`` and ``reset(seed=[s0, s1, ...])`` with ``s_i``, exactly as
    a single environment ``reset(seed=s_i)`` is seeded; later episodes draw their seeds from
    that environment's generator. ``render_mode`` may only be ``None`` or ``"rgb_array"``;
    ``parallel`` forces the parallel stepping on or off; ``arena``, ``forbid``, ``reward`` and
    ``robot_model`` are the single environment's. As a ``sync`` vector env of ``gymnasium.make``'s environments
    does, it refuses ``step`` before the first ``reset`` (``gymnasium.error.ResetNeeded``).

    ``autoreset_mode`` is a ``gymnasium.vector.AutoresetMode`` (or its value), as ``sync``'s
    ``vector_kwargs={"autoreset_mode": ...}``: ``NEXT_STEP`` (the default, above), ``SAME_STEP``
    (a truncated environment is reset within the step that truncates it, its last observation
    and info in ``info["final_obs"]`` and ``info["final_info"]``) or ``DISABLED`` (the caller
    resets with ``reset(options={"reset_mask": mask})``; stepping a truncated environment is an
    ``AssertionError``, as in ``sync``). Gymnasium's ``make_vec`` passes ``vector_kwargs`` only
    to ``sync`` and ``async``: give ``autoreset_mode=`` as a keyword of ``make_vec`` itself.

    ``copy=False`` returns the environment's own observation, reward, termination and
    truncation arrays, overwritten by the next step, and, at a step where every environment
    stepped and none was reset, an info dict of arrays also kept from step to step (a new
    dict each step); ``copy=True`` (the default, as ``sync``'s) returns new arrays.

    In either mode, an info mask (``info["_key"]``) that is all true, as every mask is at a
    step where every environment stepped, is one read-only array the environment keeps, the
    same object for every key and every step (writing into it is a ``ValueError``); a mask
    with a false entry is a new array. Gymnasium's wrappers and SB3 only read the masks.

    ``pickle`` and ``copy.deepcopy`` give an environment built with the same arguments and the
    same generators, that must be reset before it steps: the robots' states are not copied.
    """

    metadata = {"render_modes": ["rgb_array"], "autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(
        self,
        num_envs: int = 16,
        render_mode: str | None = None,
        arena: str | os.PathLike[str] = "a4",
        step_mode: StepMode = "avoidance",
        action_type: ActionType = "discrete",
        max_episode_steps: int = 500,
        max_forward_steps: int = 200,
        random_start: bool = True,
        render_width: int = 256,
        parallel: bool | None = None,
        forbid: str | os.PathLike[str] = "none",
        reward: str = "paper",
        robot_model: str = "khepera1",
        autoreset_mode: AutoresetMode | str = AutoresetMode.NEXT_STEP,
        copy: bool = True,
    ) -> None:
        try:
            self.autoreset_mode = AutoresetMode(autoreset_mode)
        except ValueError as e:
            raise ConfigError(
                f"autoreset_mode must be one of {[m.value for m in AutoresetMode]}, "
                f"not {autoreset_mode!r}"
            ) from e
        if not isinstance(copy, bool):
            raise ConfigError(f"copy must be True or False, not {copy!r}")
        self.metadata = {**self.metadata, "autoreset_mode": self.autoreset_mode}
        self._kwargs: dict[str, Any] = {
            "autoreset_mode": self.autoreset_mode,
            "num_envs": num_envs,
            "render_mode": render_mode,
            "arena": arena,
            "step_mode": step_mode,
            "action_type": action_type,
            "max_episode_steps": max_episode_steps,
            "max_forward_steps": max_forward_steps,
            "random_start": random_start,
            "render_width": render_width,
            "parallel": parallel,
            "forbid": forbid,
            "reward": reward,
            "robot_model": robot_model,
            "copy": copy,
        }
        if render_mode not in (None, "rgb_array"):
            raise ConfigError(f"render_mode must be None or 'rgb_array', not {render_mode!r}")
        self.num_envs = check_length("num_envs", num_envs)
        self.render_mode = render_mode
        self.render_width = check_length("render_width", render_width, 16)
        self.single_observation_space = observation_space()
        self.single_action_space = action_space(action_type)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.copy = copy
        self._continuous = action_type == "continuous"
        self._core = _core.VecEnvCore(
            self.num_envs,
            place(arena),
            step_mode,
            check_length("max_forward_steps", max_forward_steps, 0),
            bool(random_start),
            check_length("max_episode_steps", max_episode_steps),
            parallel,
            forbid=place(forbid),
            reward=reward,
            robot_model=robot_model,
            autoreset_mode=self.autoreset_mode.value,
            copy=copy,
        )
        # One generator per environment, as each sub-environment of a sync vector env has,
        # and the seed each has drawn for its next episode: drawn one episode ahead, so that
        # the autoresets in Rust need nothing from Python.
        self._rngs: list[np.random.Generator | None] = [None] * self.num_envs
        self._next: list[int | None] = [None] * self.num_envs
        self._reset_done = False

    def _draw(self, i: int) -> int:
        """A seed of environment ``i``'s generator, drawn as the single environment draws
        its episode's core seed."""
        rng = self._rngs[i]
        if rng is None:
            rng, _ = seeding.np_random(None)
            self._rngs[i] = rng
        return int(rng.integers(0, 2**63 - 1))

    def _start(self, i: int, seed: int | None) -> int:
        """The core seed of environment ``i``'s episode starting now (from ``seed`` when given,
        else its generator's next), its next episode's drawn and handed to the core."""
        if seed is not None:
            self._rngs[i], _ = seeding.np_random(seed)
            self._next[i] = None
        pending = self._next[i]
        now = self._draw(i) if pending is None else pending
        following = self._draw(i)
        self._next[i] = following
        self._core.set_next_seed(i, following)
        return now

    def _refill(self) -> None:
        """Draws a next seed for every environment whose autoreset used its own."""
        for i in self._core.take_used_seeds():
            following = self._draw(i)
            self._next[i] = following
            self._core.set_next_seed(i, following)

    def reset(
        self,
        *,
        seed: int | list[int | None] | None = None,
        options: dict[str, Any] | None = None,
    ) -> tuple[npt.NDArray[np.float32], dict[str, Any]]:
        mask = None
        if options is not None and "reset_mask" in options:
            options = dict(options)
            mask = _reset_mask(options.pop("reset_mask"), self.num_envs)
        reject_options(options)
        if seed is None:
            seeds: list[int | None] = [None] * self.num_envs
        elif isinstance(seed, (int, np.integer)) and not isinstance(seed, bool):
            seeds = [int(seed) + i for i in range(self.num_envs)]
        elif isinstance(seed, (list, tuple)):
            seeds = list(seed)
            if len(seeds) != self.num_envs:
                raise ConfigError(
                    f"reset(seed=[...]) needs one seed per environment ({self.num_envs}), "
                    f"not {len(seeds)}"
                )
        else:
            raise ConfigError(f"seed must be None, an int or a list of ints, not {seed!r}")
        self._core.take_used_seeds()
        if mask is not None:
            core = np.array(
                [self._start(i, s) if mask[i] else 0 for i, s in enumerate(seeds)],
                dtype=np.uint64,
            )
            return self._core.reset_some(mask, core)
        core = np.array([self._start(i, s) for i, s in enumerate(seeds)], dtype=np.uint64)
        self._reset_done = True
        return self._core.reset(core)

    def step(
        self, actions: npt.NDArray[Any]
    ) -> tuple[
        npt.NDArray[np.float32],
        npt.NDArray[np.float64],
        npt.NDArray[np.bool_],
        npt.NDArray[np.bool_],
        dict[str, Any],
    ]:
        if not self._reset_done:
            raise ResetNeeded("Cannot call env.step() before calling env.reset()")
        if self._continuous:
            a = np.ascontiguousarray(actions, dtype=np.float32).reshape(self.num_envs, 2)
            out = self._core.step_continuous(a)
        else:
            try:
                # An int64 array of shape (N,), as the action space samples, goes as it is.
                out = self._core.step(actions)
            except TypeError:
                # Anything else (a list, another dtype or shape) is converted first: the core
                # refuses it before stepping anything.
                out = self._core.step(_discrete(actions))
        if self._core.seeds_used:
            self._refill()
        return out

    def render(self) -> tuple[npt.NDArray[np.uint8], ...] | None:
        if self.render_mode != "rgb_array":
            return None
        return tuple(self._core.render_rgb(i, self.render_width) for i in range(self.num_envs))

    def __getstate__(self) -> dict[str, Any]:
        return {
            "kwargs": self._kwargs,
            "rngs": [None if g is None else g.bit_generator.state for g in self._rngs],
            "next": self._next,
            "spec": self.spec,
        }

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__init__(**state["kwargs"])  # type: ignore[misc]
        self.spec = state["spec"]
        for i, saved in enumerate(state["rngs"]):
            if saved is not None:
                rng = np.random.Generator(np.random.PCG64())
                rng.bit_generator.state = saved
                self._rngs[i] = rng
        self._next = list(state["next"])


def _discrete(actions: Any) -> npt.NDArray[np.int64]:
    """Discrete actions as the core's int64 array; anything but integers is an
    ``InputError``."""
    a = np.asarray(actions)
    if not np.issubdtype(a.dtype, np.integer):
        raise InputError(
            f"discrete actions are integers from 0 to {_core.ACTIONS - 1}, "
            f"not an array of {a.dtype}"
        )
    return np.ascontiguousarray(a, dtype=np.int64).reshape(-1)


# The keywords of ``SyncVectorEnv`` and what the Rust vector environment does with each.
_SYNC_VECTOR_KWARGS = ("autoreset_mode", "copy", "observation_mode")


def make_vec(
    num_envs: int = 16,
    *,
    vector_kwargs: dict[str, Any] | None = None,
    wrappers: Sequence[Callable[[gym.Env[Any, Any]], gym.Wrapper[Any, Any, Any, Any]]]
    | None = None,
    **kwargs: Any,
) -> VectorEnv[Any, Any, Any]:
    """``gymnasium.make_vec(ENV_ID, num_envs, ...)`` taking what ``vectorization_mode="sync"``
    takes (Gymnasium's own ``make_vec`` refuses ``vector_kwargs`` and ``wrappers`` in
    ``vector_entry_point`` mode before the environment is built).

    Without ``wrappers`` it is the package's vector environment
    (:class:`KheperaAvoidVectorEnv`, stepped in Rust). ``vector_kwargs`` are
    ``SyncVectorEnv``'s: ``autoreset_mode`` (``NEXT_STEP``, ``SAME_STEP`` or ``DISABLED``, as
    the constructor's), ``copy`` (``False``: the observations, rewards, terminations and
    truncations are the environment's own arrays, overwritten by the next step) and
    ``observation_mode="same"`` (the only mode of identical sub-environments); any other key is
    a ``ConfigError``. ``kwargs`` are the constructor's.

    With ``wrappers`` (functions of one environment, as ``sync`` takes them) each
    sub-environment is ``gymnasium.make(ENV_ID, **kwargs)`` wrapped by them in order, and the
    vector env is Gymnasium's ``SyncVectorEnv`` over them with ``vector_kwargs``: exactly what
    ``vectorization_mode="sync"`` builds, since a wrapper runs Python on one environment at a
    time and the robots cannot be stepped together under it. ``parallel`` is then refused.
    """
    options = dict(vector_kwargs or {})
    unknown = sorted(set(options) - set(_SYNC_VECTOR_KWARGS))
    if unknown:
        raise ConfigError(
            f"vector_kwargs may hold {list(_SYNC_VECTOR_KWARGS)}, not {unknown}"
        )
    copy = options.pop("copy", True)
    if not isinstance(copy, bool):
        raise ConfigError("vector_kwargs['copy'] must be True or False")
    mode = options.pop("observation_mode", "same")
    if mode != "same":
        raise ConfigError(
            f"vector_kwargs['observation_mode'] must be 'same' (the sub-environments' "
            f"spaces are identical), not {mode!r}"
        )
    if "autoreset_mode" in options and "autoreset_mode" in kwargs:
        raise ConfigError("autoreset_mode is given twice: as a keyword and in vector_kwargs")
    if wrappers:
        if "parallel" in kwargs:
            raise ConfigError(
                "parallel is the Rust vector environment's: with wrappers the "
                "sub-environments are stepped one by one by gymnasium's SyncVectorEnv"
            )
        sync_kwargs = {**(vector_kwargs or {})}
        if "autoreset_mode" in kwargs:
            sync_kwargs["autoreset_mode"] = AutoresetMode(kwargs.pop("autoreset_mode"))
        return gym.make_vec(
            "khepera_rl/KheperaAvoid-v0",
            num_envs=num_envs,
            vectorization_mode="sync",
            vector_kwargs=sync_kwargs,
            wrappers=wrappers,
            **kwargs,
        )
    if "autoreset_mode" in options:
        kwargs["autoreset_mode"] = options.pop("autoreset_mode")
    if not copy:
        kwargs["copy"] = False
    env = gym.make_vec(
        "khepera_rl/KheperaAvoid-v0",
        num_envs=num_envs,
        vectorization_mode="vector_entry_point",
        **kwargs,
    )
    return cast(KheperaAvoidVectorEnv, env)
