"""KheperaAvoidVectorEnv: N simulators stepped in Rust in one call."""

from __future__ import annotations

import inspect
from typing import Any

import gymnasium as gym
import numpy as np
import pytest

import khepera_rl as k
from khepera_rl.vector import KheperaAvoidVectorEnv, VectorEnvOptions


def test_make_vec_uses_the_rust_vector_env() -> None:
    envs = gym.make_vec(k.ENV_ID, num_envs=16, vectorization_mode="vector_entry_point")
    assert isinstance(envs.unwrapped, k.KheperaAvoidVectorEnv)
    obs, info = envs.reset(seed=0)
    assert obs.shape == (16, 8) and obs.dtype == np.float32
    obs, reward, terminated, truncated, info = envs.step(envs.action_space.sample())
    assert obs.shape == (16, 8)
    assert reward.shape == (16,) and set(np.unique(reward)) <= {-1.0, 0.0, 1.0}
    assert terminated.dtype == np.bool_ and not terminated.any()
    assert truncated.shape == (16,)
    assert envs.observation_space.contains(obs)
    envs.close()


def test_vector_env_matches_the_single_env_core() -> None:
    vec = k._core.VecEnvCore(3, parallel=False)
    singles = [k._core.EnvCore() for _ in range(3)]
    seeds = np.array([100, 101, 102], dtype=np.uint64)
    obs, _ = vec.reset(seeds)
    for i, s in enumerate(singles):
        o, _ = s.reset(100 + i)
        assert np.array_equal(obs[i], o)
    rng = np.random.default_rng(0)
    for _ in range(50):
        actions = rng.integers(0, 25, size=3)
        obs, reward, _, _, _ = vec.step(actions)
        for i, s in enumerate(singles):
            o, r, _ = s.step(int(actions[i]))
            assert np.array_equal(obs[i], o) and reward[i] == r


@pytest.mark.parametrize("mode", ["NextStep", "SameStep"])
def test_parallel_and_sequential_stepping_agree(mode: str) -> None:
    a = k.KheperaAvoidVectorEnv(num_envs=8, parallel=True, max_episode_steps=20,
                                autoreset_mode=mode)
    b = k.KheperaAvoidVectorEnv(num_envs=8, parallel=False, max_episode_steps=20,
                                autoreset_mode=mode)
    assert a._core.parallel and not b._core.parallel
    oa, _ = a.reset(seed=5)
    ob, _ = b.reset(seed=5)
    assert np.array_equal(oa, ob)
    rng = np.random.default_rng(1)
    for _ in range(60):
        actions = rng.integers(0, 25, size=8)
        ra, rb = a.step(actions), b.step(actions)
        for x, y in zip(ra[:4], rb[:4]):
            assert np.array_equal(x, y)
        assert sorted(ra[4]) == sorted(rb[4])
        for key, value in ra[4].items():
            if key not in ("final_obs", "final_info"):
                assert np.array_equal(value, rb[4][key]), key
    ca = k._core.VecEnvCore(8, parallel=True)
    cb = k._core.VecEnvCore(8, parallel=False)
    actions = rng.integers(0, 25, size=(30, 8))
    assert np.array_equal(ca.rollout(actions), cb.rollout(actions))


def test_next_step_autoreset() -> None:
    envs = k.KheperaAvoidVectorEnv(num_envs=2, max_episode_steps=3)
    envs.reset(seed=0)
    actions = np.array([24, 0])
    truncs = [envs.step(actions)[3].copy() for _ in range(4)]
    assert [t.tolist() for t in truncs[:3]] == [[False, False], [False, False], [True, True]]
    # The step after truncation resets: reward 0, not truncated, a fresh episode.
    obs, reward, terminated, truncated, _ = envs.step(actions)
    assert not truncated.any()
    assert truncs[3].tolist() == [False, False]


def test_continuous_vector_env() -> None:
    envs = k.KheperaAvoidVectorEnv(num_envs=4, action_type="continuous")
    envs.reset(seed=0)
    obs, *_ = envs.step(envs.action_space.sample())
    assert obs.shape == (4, 8)
    with pytest.raises(k.InputError):
        envs._core.step_continuous(np.zeros((4, 3), dtype=np.float32))


def test_wrong_number_of_actions_is_an_input_error() -> None:
    envs = k.KheperaAvoidVectorEnv(num_envs=4)
    envs.reset(seed=0)
    with pytest.raises(k.InputError):
        envs.step(np.zeros(3, dtype=np.int64))


def test_vector_render() -> None:
    envs = k.KheperaAvoidVectorEnv(num_envs=2, render_mode="rgb_array", render_width=64)
    envs.reset(seed=0)
    frames = envs.render()
    assert frames is not None and len(frames) == 2 and frames[0].shape[1:] == (64, 3)


def test_the_vector_env_refuses_a_step_before_reset_as_sync_does() -> None:
    from gymnasium.error import ResetNeeded

    actions = np.zeros(2, dtype=np.int64)
    sync = gym.make_vec(k.ENV_ID, num_envs=2, vectorization_mode="sync")
    with pytest.raises(ResetNeeded):
        sync.step(actions)
    ours = gym.make_vec(k.ENV_ID, num_envs=2)
    with pytest.raises(ResetNeeded):
        ours.step(actions)
    ours.reset(seed=1)
    ours.step(actions)


def test_the_vector_env_pickles() -> None:
    import pickle

    env = gym.make_vec(k.ENV_ID, num_envs=3, max_episode_steps=7, arena="cluttered")
    env.reset(seed=5)
    copy = pickle.loads(pickle.dumps(env))
    assert copy.num_envs == 3 and copy.spec == env.spec
    # The copy has the same generators: its next episodes are seeded as the original's.
    a, _ = env.reset()
    b, _ = copy.reset()
    assert np.array_equal(a, b)
    actions = np.arange(3, dtype=np.int64)
    for _ in range(9):
        x = env.step(actions)
        y = copy.step(actions)
        for u, v in zip(x[:4], y[:4], strict=True):
            assert np.array_equal(u, v)


def test_make_vec_applies_wrappers_as_sync_does() -> None:
    from gymnasium.wrappers import ClipReward, TransformObservation

    def wrappers() -> list[Any]:
        return [
            lambda env: ClipReward(env, 0, 1),
            lambda env: TransformObservation(env, lambda o: o * 2, env.observation_space),
        ]

    kwargs: dict[str, Any] = {"max_episode_steps": 4, "vector_kwargs": {"autoreset_mode": "SameStep"}}
    ours = k.make_vec(3, wrappers=wrappers(), **kwargs)
    sync = gym.make_vec(k.ENV_ID, num_envs=3, vectorization_mode="sync", wrappers=wrappers(),
                        **kwargs)
    assert ours.metadata["autoreset_mode"] == sync.metadata["autoreset_mode"]
    plain = k.KheperaAvoidVectorEnv(num_envs=3, max_episode_steps=4, autoreset_mode="SameStep")
    a, _ = ours.reset(seed=2)
    b, _ = sync.reset(seed=2)
    c, _ = plain.reset(seed=2)
    # The wrappers ran: observations doubled.
    assert np.array_equal(a, b) and np.array_equal(a, 2 * c)
    rng = np.random.default_rng(3)
    rewards = []
    for _ in range(10):
        actions = rng.integers(0, 25, size=3)
        x, y, z = ours.step(actions), sync.step(actions), plain.step(actions)
        for u, v in zip(x[:4], y[:4], strict=True):
            assert np.array_equal(u, v)
        assert sorted(x[4]) == sorted(y[4])
        assert np.array_equal(x[1], np.clip(z[1], 0, 1))
        rewards.append(z[1])
    # The unwrapped rewards had collisions (-1) that the wrapped ones clip to 0.
    assert (np.concatenate(rewards) == -1).any()
    with pytest.raises(k.ConfigError, match="parallel"):
        k.make_vec(2, wrappers=wrappers(), parallel=True)


def test_copy_false_returns_the_envs_own_buffers() -> None:
    envs = k.make_vec(2, vector_kwargs={"copy": False})
    obs, _ = envs.reset(seed=0)
    first = envs.step(np.array([3, 4]))
    second = envs.step(np.array([5, 6]))
    for x, y in zip(first[:4], second[:4], strict=True):
        assert x is y
    copied = k.make_vec(2)
    copied.reset(seed=0)
    a, b = copied.step(np.array([3, 4])), copied.step(np.array([5, 6]))
    assert a[0] is not b[0] and np.array_equal(first[0], b[0])


def test_rollout_steps_as_step_does_without_the_info() -> None:
    a = k._core.VecEnvCore(3, max_episode_steps=2**32 - 1)
    b = k._core.VecEnvCore(3, max_episode_steps=2**32 - 1)
    seeds = np.array([4, 5, 6], dtype=np.uint64)
    a.reset(seeds)
    b.reset(seeds)
    actions = np.random.default_rng(0).integers(0, 25, size=(40, 3))
    rewards = a.rollout(actions)
    assert rewards.shape == (40, 3)
    for t, row in enumerate(actions):
        assert np.array_equal(b.step(row)[1], rewards[t])
    assert np.array_equal(a.step(actions[0])[0], b.step(actions[0])[0])


@pytest.mark.parametrize("mode", ["NextStep", "SameStep"])
def test_copy_false_gives_the_same_values_and_info(mode: str) -> None:
    kept = k.KheperaAvoidVectorEnv(num_envs=3, max_episode_steps=4, autoreset_mode=mode,
                                   copy=False)
    fresh = k.KheperaAvoidVectorEnv(num_envs=3, max_episode_steps=4, autoreset_mode=mode)
    kept.reset(seed=8)
    fresh.reset(seed=8)
    rng = np.random.default_rng(5)
    infos = []
    for _ in range(11):
        actions = rng.integers(0, 25, size=3)
        a, b = kept.step(actions), fresh.step(actions)
        for x, y in zip(a[:4], b[:4], strict=True):
            assert x.dtype == y.dtype and np.array_equal(x, y)
        assert sorted(a[4]) == sorted(b[4])
        for key, value in b[4].items():
            if key not in ("final_obs", "final_info"):
                assert value.dtype == a[4][key].dtype and np.array_equal(value, a[4][key]), key
        infos.append(a[4])
    # A kept info is a new dict each step: a key added to one is not in the next.
    infos[0]["episode"] = 1
    assert "episode" not in infos[1]


def test_the_adapters_options_are_the_constructors_keywords() -> None:
    keywords = set(inspect.signature(KheperaAvoidVectorEnv).parameters)
    assert set(VectorEnvOptions.__annotations__) == keywords - {"num_envs", "autoreset_mode", "copy"}


@pytest.mark.parametrize("copy", [True, False])
def test_an_all_true_mask_is_one_read_only_array(copy: bool) -> None:
    envs = k.KheperaAvoidVectorEnv(num_envs=3, max_episode_steps=3, copy=copy,
                                   autoreset_mode="SameStep")
    _, first = envs.reset(seed=0)
    actions = np.array([1, 7, 24])
    infos = [first] + [envs.step(actions)[4] for _ in range(3)]
    # Every key reported by every environment: each mask is the env's one all-true array,
    # which nobody can write into.
    masks = [info[key] for info in infos for key in info if key.startswith("_")
             and key not in ("_final_obs", "_final_info")]
    assert len(masks) == 7 + 11 + 11 + 7  # reset, two steps, the step that reset
    assert all(m is masks[0] for m in masks)
    assert masks[0].dtype == np.bool_ and masks[0].all() and masks[0].shape == (3,)
    assert not masks[0].flags.writeable
    with pytest.raises(ValueError):
        masks[0][0] = False
    # The last step ended every episode (SAME_STEP): its final_info's masks are that array too.
    assert infos[3]["final_info"]["_g"] is masks[0] and infos[3]["_final_obs"] is masks[0]


def test_a_partial_mask_is_a_new_array() -> None:
    envs = k.KheperaAvoidVectorEnv(num_envs=3, autoreset_mode="Disabled")
    envs.reset(seed=0)
    _, info = envs.reset(options={"reset_mask": np.array([True, False, True])})
    assert info["_pose"].tolist() == [True, False, True]
    assert info["_pose"].flags.writeable
    info["_pose"][1] = True


def test_copy_true_infos_are_not_overwritten_by_later_steps() -> None:
    import copy

    envs = k.KheperaAvoidVectorEnv(num_envs=4)
    envs.reset(seed=3)
    rng = np.random.default_rng(2)
    kept, saved = [], []
    for _ in range(6):
        out = envs.step(rng.integers(0, 25, size=4))
        kept.append(out)
        saved.append(copy.deepcopy(out))
    for out, was in zip(kept, saved, strict=True):
        for x, y in zip(out[:4], was[:4], strict=True):
            assert np.array_equal(x, y)
        assert sorted(out[4]) == sorted(was[4])
        for key, value in out[4].items():
            assert np.array_equal(value, was[4][key]), key
    # The steps differ, so equal saved copies do say nothing was overwritten.
    assert not np.array_equal(kept[0][4]["pose"], kept[-1][4]["pose"])


@pytest.mark.parametrize("action", [[3, 4], np.array([3, 4], dtype=np.int32),
                                    np.array([[3], [4]], dtype=np.int64)])
def test_actions_not_an_int64_vector_are_converted(action: Any) -> None:
    a = k.KheperaAvoidVectorEnv(num_envs=2)
    b = k.KheperaAvoidVectorEnv(num_envs=2)
    a.reset(seed=1)
    b.reset(seed=1)
    x, y = a.step(action), b.step(np.array([3, 4], dtype=np.int64))
    for u, v in zip(x[:4], y[:4], strict=True):
        assert np.array_equal(u, v)
    with pytest.raises(k.InputError):
        a.step(np.array([0.5, 1.0]))
