"""khepera_rl.sb3.KheperaVecEnv: the Rust vector env as a Stable-Baselines3 VecEnv (the
``baselines`` extra)."""

from __future__ import annotations

import subprocess
import sys
from typing import Any

import gymnasium as gym
import numpy as np
import pytest

import khepera_rl as k

pytest.importorskip("stable_baselines3")

from stable_baselines3.common.vec_env import (  # noqa: E402
    DummyVecEnv,
    VecCheckNan,
    VecEnv,
    VecMonitor,
    VecNormalize,
)

from khepera_rl.sb3 import KheperaVecEnv  # noqa: E402


def test_the_base_package_does_not_import_stable_baselines3() -> None:
    code = "import sys, khepera_rl; print('stable_baselines3' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_sb3s_own_check_vecenv() -> None:
    checker = pytest.importorskip(
        "stable_baselines3.common.vec_env_checker",
        reason="this Stable-Baselines3 has no check_vecenv",
    )
    checker.check_vecenv(KheperaVecEnv(4))


def dummy(n: int, max_episode_steps: int) -> DummyVecEnv:
    return DummyVecEnv(
        [lambda: gym.make(k.ENV_ID, max_episode_steps=max_episode_steps) for _ in range(n)]
    )


def test_it_steps_as_sb3s_dummy_vec_env_of_the_single_env_value_for_value() -> None:
    """SB3's own VecEnv over the registered environment is the reference: same observations,
    rewards, dones, infos and terminal observations, episodes ending and restarting included."""
    ours, ref = KheperaVecEnv(3, max_episode_steps=4), dummy(3, 4)
    assert isinstance(ours, VecEnv)
    assert ours.observation_space == ref.observation_space
    assert ours.action_space == ref.action_space
    ours.seed(7)
    ref.seed(7)
    assert np.array_equal(ours.reset(), ref.reset())
    rng = np.random.default_rng(2)
    ended = 0
    for _ in range(13):
        actions = rng.integers(0, 25, size=3)
        (oa, ra, da, ia), (ob, rb, db, ib) = ours.step(actions), ref.step(actions)
        assert np.array_equal(oa, ob) and oa.dtype == ob.dtype
        assert np.array_equal(ra, rb) and ra.dtype == rb.dtype == np.float32
        assert np.array_equal(da, db) and da.dtype == np.bool_
        for x, y in zip(ia, ib, strict=True):
            assert sorted(x) == sorted(y)
            for key in x:
                assert np.array_equal(x[key], y[key]), key
        for x, y in zip(ours.reset_infos, ref.reset_infos, strict=True):
            assert sorted(x) == sorted(y)
        ended += int(da.sum())
    assert ended == 9  # three episodes of four steps in each of the three environments


def test_sb3s_vec_wrappers_run_over_it() -> None:
    envs = VecNormalize(VecMonitor(VecCheckNan(KheperaVecEnv(4, max_episode_steps=5),
                                                raise_exception=True)))
    obs = envs.reset()
    assert obs.shape == (4, 8)
    episodes: list[dict[str, Any]] = []
    for _ in range(10):
        actions = np.array([envs.action_space.sample() for _ in range(4)])
        obs, rewards, dones, infos = envs.step(actions)
        assert obs.shape == (4, 8) and rewards.shape == (4,) and dones.shape == (4,)
        episodes += [i["episode"] for i in infos if "episode" in i]
    # VecMonitor saw every episode end: two of five steps in each environment.
    assert len(episodes) == 8 and all(e["l"] == 5 for e in episodes)
    assert envs.get_attr("render_mode") == [None] * 4
    assert envs.env_is_wrapped(gym.Wrapper) == [False] * 4
    envs.close()


def test_continuous_actions_and_render() -> None:
    envs = KheperaVecEnv(2, action_type="continuous", render_mode="rgb_array", render_width=32)
    envs.reset()
    obs, *_ = envs.step(np.zeros((2, 2), dtype=np.float32))
    assert obs.shape == (2, 8)
    images = envs.get_images()
    assert len(images) == 2 and images[0] is not None and images[0].shape[1:] == (32, 3)


def test_bad_uses_say_why() -> None:
    envs = KheperaVecEnv(2)
    with pytest.raises(k.ConfigError, match="all of them"):
        envs.set_attr("render_width", 64, indices=[0])
    envs.set_options({"arena": "cluttered"})
    with pytest.raises(k.ConfigError, match="no reset options"):
        envs.reset()


def test_ppo_learns_through_it() -> None:
    """A short PPO run through the adapter (8,192 moves) learns the paper's avoidance: in the
    criterion's frozen test (``judge``: 50 moves from each start pose of a4) the trained policy
    collides no more than the criterion allows, and its L+ - L- beats the same network's before
    training and the random policy's by 0.3 or more. (Over PPO seeds 0-3 the trained policy's
    L+ - L- was 0.94-0.97, the untrained ones' -0.39 to 0.49, random's 0.29.)"""
    import torch
    from stable_baselines3 import PPO

    torch.set_num_threads(1)
    envs = KheperaVecEnv(8, max_episode_steps=100)
    model = PPO("MlpPolicy", envs, n_steps=64, batch_size=128, n_epochs=4, seed=0,
                learning_rate=3e-3, ent_coef=0.01, device="cpu")

    def margin(policy: Any) -> float:
        out = k.judge(policy, seed=1)
        return float(out["l_plus"]) - float(out["l_minus"])

    def greedy(s: Any) -> int:
        return int(model.predict(s, deterministic=True)[0])

    before, random = margin(greedy), margin("random")
    model.learn(total_timesteps=8 * 64 * 16)
    after = k.judge(greedy, seed=1)
    assert after["l_minus"] <= after["max_collisions"], after
    assert margin(greedy) >= max(before, random) + 0.3, (before, random, after)


def test_per_env_infos_follow_each_keys_mask() -> None:
    """A vector info where some environments did not report: each environment's dict has
    exactly the keys its mask entries say, with its values."""
    from khepera_rl.sb3 import _per_env

    envs = k.KheperaAvoidVectorEnv(num_envs=3, autoreset_mode="Disabled")
    envs.reset(seed=0)
    envs.step(np.array([1, 2, 3]))
    _, info = envs.reset(options={"reset_mask": np.array([True, False, True])})
    per_env = _per_env(info, 3)
    assert [sorted(d) for d in per_env] == [sorted(k_ for k_ in info if not k_.startswith("_"))
                                            if i != 1 else [] for i in range(3)]
    for i in (0, 2):
        assert np.array_equal(per_env[i]["pose"], info["pose"][i])
        assert per_env[i]["g"] == info["g"][i] and type(per_env[i]["g"]) is float
    # A complete step: every environment has every key.
    _, _, _, _, step = envs.step(np.array([4, 5, 6]))
    per_env = _per_env(step, 3)
    assert all(len(d) == 11 for d in per_env)
    assert [d["control_steps"] for d in per_env] == step["control_steps"].tolist()
