"""The package as the Gymnasium, SB3 and multiprocessing ecosystem expects it: the registered
time limit, one behaviour in every vectorization mode, picklable exceptions in the builtin
hierarchy, learners that step the environment, and typed results pandas loads."""

from __future__ import annotations

import copy
import pickle
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import pandas as pd
import pytest
from gymnasium.utils.env_checker import check_env

import khepera_rl as k

# --- the episode limit -----------------------------------------------------------------------


def episode_length(env: gym.Env[Any, Any], limit: int) -> int:
    env.reset(seed=0)
    for t in range(1, limit + 2):
        _, _, terminated, truncated, _ = env.step(env.action_space.sample())
        assert terminated is False
        if truncated:
            return t
    return -1


def test_the_limit_is_registered_and_timelimit_truncates() -> None:
    assert gym.spec(k.ENV_ID).max_episode_steps == k.MAX_EPISODE_STEPS == 500
    assert episode_length(gym.make(k.ENV_ID), 600) == 500
    assert episode_length(gym.make(k.ENV_ID, max_episode_steps=1000), 1100) == 1000
    # The environment itself never truncates.
    env = k.KheperaAvoidEnv()
    env.reset(seed=0)
    for _ in range(600):
        assert env.step(0)[3] is False


@pytest.mark.parametrize("mode", ["sync", "async", "vector_entry_point"])
def test_every_vectorization_mode_honours_max_episode_steps(mode: str) -> None:
    envs = gym.make_vec(k.ENV_ID, num_envs=2, vectorization_mode=mode, max_episode_steps=7)
    envs.reset(seed=3)
    truncated = [envs.step(np.array([12, 12]))[3].tolist() for _ in range(7)]
    assert truncated[:6] == [[False, False]] * 6 and truncated[6] == [True, True]
    envs.close()


def test_gym_make_with_the_module_prefix_needs_no_import() -> None:
    env = gym.make("khepera_rl:khepera_rl/KheperaAvoid-v0")
    assert isinstance(env.unwrapped, k.KheperaAvoidEnv)


# --- one behaviour across vectorization modes ------------------------------------------------


def assert_same_step(a: tuple[Any, ...], b: tuple[Any, ...]) -> None:
    for x, y in zip(a[:4], b[:4]):
        assert x.dtype == y.dtype, (x.dtype, y.dtype)
        assert np.array_equal(x, y)
    ia, ib = a[4], b[4]
    assert sorted(ia) == sorted(ib), (sorted(ia), sorted(ib))
    for key in ia:
        assert ia[key].dtype == ib[key].dtype, key
        assert np.array_equal(ia[key], ib[key]), key


@pytest.mark.parametrize("seed", [5, [10, 20, 30]])
def test_the_vector_entry_point_equals_sync_value_for_value(seed: int | list[int]) -> None:
    kwargs: dict[str, Any] = {"num_envs": 3, "max_episode_steps": 4}
    vec = gym.make_vec(k.ENV_ID, vectorization_mode="vector_entry_point", **kwargs)
    sync = gym.make_vec(k.ENV_ID, vectorization_mode="sync", **kwargs)
    ov, iv = vec.reset(seed=seed)
    os_, is_ = sync.reset(seed=seed)
    assert np.array_equal(ov, os_)
    assert sorted(iv) == sorted(is_)
    rng = np.random.default_rng(0)
    # Several episodes: truncation, the reset step, the seeds of later episodes.
    for _ in range(14):
        actions = rng.integers(0, 25, size=3)
        assert_same_step(vec.step(actions), sync.step(actions))
    vec.close()
    sync.close()


def test_sub_env_zero_seeded_s_is_a_single_env_seeded_s() -> None:
    vec = k.KheperaAvoidVectorEnv(num_envs=2)
    single = gym.make(k.ENV_ID)
    ov, _ = vec.reset(seed=42)
    o1, _ = single.reset(seed=42)
    assert np.array_equal(ov[0], o1)
    for a in [3, 17, 24, 0, 9]:
        ov, rv, *_ = vec.step(np.array([a, 0]))
        o1, r1, *_ = single.step(a)
        assert np.array_equal(ov[0], o1) and rv[0] == r1


def test_a_list_of_seeds_seeds_each_environment() -> None:
    vec = k.KheperaAvoidVectorEnv(num_envs=3)
    obs, _ = vec.reset(seed=[10, 20, 30])
    for i, s in enumerate([10, 20, 30]):
        single = k.KheperaAvoidEnv()
        assert np.array_equal(obs[i], single.reset(seed=s)[0])
    with pytest.raises(k.ConfigError, match="one seed per environment"):
        vec.reset(seed=[1, 2])


def test_async_vector_env_reports_a_bad_action_to_the_parent() -> None:
    envs = gym.make_vec(k.ENV_ID, num_envs=2, vectorization_mode="async")
    envs.reset(seed=0)
    with pytest.raises(k.InputError):
        envs.step(np.array([3, 99]))
    envs.close(terminate=True)


# --- exceptions ------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("cls", "builtin"),
    [
        (k.ArenaError, ValueError),
        (k.ConfigError, ValueError),
        (k.ModelError, ValueError),
        (k.InputError, ValueError),
        (k.IoError, OSError),
        (k.MissingFileError, FileNotFoundError),
    ],
)
def test_every_exception_pickles_and_sits_in_the_builtin_hierarchy(
    cls: type[Exception], builtin: type[Exception]
) -> None:
    assert issubclass(cls, k.KheperaError) and issubclass(cls, builtin)
    e = cls("something: wrong")
    back = pickle.loads(pickle.dumps(e))
    assert type(back) is cls and str(back) == "something: wrong"


def test_a_missing_file_is_a_file_not_found_error(tmp_path: Path) -> None:
    with pytest.raises(FileNotFoundError):
        k.Learner.load(tmp_path / "absent.kmodel")
    with pytest.raises(FileNotFoundError):
        k.arena(str(tmp_path / "absent.toml"))


@pytest.mark.parametrize("seed", [-1, 2**64])
def test_an_out_of_range_seed_is_a_value_error(seed: int) -> None:
    with pytest.raises(ValueError, match="seed must be an integer from 0 to"):
        k.Learner("qtable", seed=seed)
    with pytest.raises(ValueError, match="invalid setting `seeds`"):
        k.run("braitenberg", seeds=[seed], steps=5)


def test_a_negative_count_is_a_value_error() -> None:
    with pytest.raises(k.ConfigError, match="steps"):
        k.run("braitenberg", seeds=[1], steps=-5)


# --- learners step the environment -----------------------------------------------------------


def test_action_index_and_action_command_are_inverse() -> None:
    for i in range(k.ACTIONS):
        left, right = k.action_command(i)
        assert k.action_index(left, right) == i
    assert k.action_index(7, -12, nearest=True) == k.action_index(5, -10)
    with pytest.raises(k.InputError, match="not an action of the tabular set"):
        k.action_index(7, 0)
    with pytest.raises(k.InputError, match="0 to 24"):
        k.action_command(25)


@pytest.mark.parametrize("name", ["qtable", "som", "mlp"])
def test_a_learner_steps_the_environment_through_act_index(name: str) -> None:
    env = gym.make(k.ENV_ID)
    learner = k.Learner(name, seed=1)
    obs, _ = env.reset(seed=1)
    for _ in range(20):
        # A copy decides as the learner would (ties are broken by its random generator).
        left, right = learner.copy().act(obs)
        action = learner.act_index(obs)
        assert isinstance(action, int) and 0 <= action < k.ACTIONS
        assert action == k.action_index(left, right, nearest=True)
        obs, *_ = env.step(action)


def test_batched_act_matches_one_by_one() -> None:
    learner = k.Learner("qtable", seed=2)
    learner.train(iterations=200, test_moves=0)
    batch = np.random.default_rng(0).uniform(0, 1, size=(16, 8)).astype(np.float32)
    # Copies in the same state: a batch is decided as the situations one by one, in order.
    commands = learner.copy().act(batch)
    indices = learner.copy().act_index(batch)
    one, other = learner.copy(), learner.copy()
    assert commands.shape == (16, 2) and commands.dtype == np.int16
    assert indices.shape == (16,) and indices.dtype == np.int64
    for i, s in enumerate(batch):
        assert tuple(commands[i]) == one.act(s)
        assert indices[i] == other.act_index(s)
    assert learner.act(batch.tolist()).shape == (16, 2)


def test_a_learner_trains_with_its_own_seed() -> None:
    a = k.Learner("qtable", seed=1).train(iterations=100, test_moves=20)
    b = k.Learner("qtable", seed=1).train(iterations=100, test_moves=20, seed=1)
    c = k.Learner("qtable", seed=1).train(iterations=100, test_moves=20, seed=0)
    assert list(a["seed"]) == [1, 1]
    assert np.array_equal(a["distance_mm"], b["distance_mm"])
    assert not np.array_equal(a["distance_mm"], c["distance_mm"])


def test_a_pickled_learner_keeps_its_seed() -> None:
    learner = k.Learner("som", seed=9)
    assert pickle.loads(pickle.dumps(learner)).seed == 9


# --- typed results ---------------------------------------------------------------------------


def test_every_result_type_loads_into_pandas() -> None:
    runs = k.run("braitenberg", seeds=[1, 2], steps=30)
    assert isinstance(runs, k.RunResults)
    assert len(pd.DataFrame(runs)) == 2 and len(runs.to_pandas()) == 2
    assert len(pd.DataFrame(runs.curves)) == runs.curves.num_rows > 0
    trained = k.Learner("qtable", seed=3).train(iterations=50, test_moves=10)
    assert isinstance(trained, k.RunResults)
    assert list(pd.DataFrame(trained)["phase"]) == ["learning", "test"]
    compared = k.compare(["qtable"], runs=2, budget=100, every=50, test_moves=5, curves=False)
    assert isinstance(compared, k.ComparisonResults)
    rows = pd.DataFrame(compared)
    assert list(rows["learner"]) == ["qtable", "braitenberg", "random"]
    assert len(pd.DataFrame(compared.cells)) == 6
    assert compared.config["max_collisions"] == 0.02
    back = pickle.loads(pickle.dumps(compared))
    assert back.total_steps == compared.total_steps and list(back["learner"]) == list(rows["learner"])


# --- strict inputs, warnings, copies mid-episode --------------------------------------------


@pytest.mark.parametrize("action", [3.7, "3", True, None, np.float64(2.0)])
def test_a_discrete_action_must_be_an_integer(action: object) -> None:
    env = k.KheperaAvoidEnv()
    env.reset(seed=0)
    with pytest.raises(k.InputError, match="integer from 0 to 24"):
        env.step(action)


def test_numpy_integers_are_discrete_actions() -> None:
    env = k.KheperaAvoidEnv()
    env.reset(seed=0)
    env.step(np.int64(3))
    env.step(np.array(3))
    env.step(np.array([3]))


def test_a_nan_continuous_action_is_refused_and_out_of_range_is_clipped() -> None:
    env = k.KheperaAvoidEnv(action_type="continuous")
    env.reset(seed=0)
    with pytest.raises(k.InputError):
        env.step(np.array([np.nan, 0.0], dtype=np.float32))
    a, b = k.KheperaAvoidEnv(action_type="continuous"), k.KheperaAvoidEnv(action_type="continuous")
    a.reset(seed=4)
    b.reset(seed=4)
    assert np.array_equal(a.step([3.0, -7.0])[0], b.step([1.0, -1.0])[0])


def test_unknown_reset_options_are_refused() -> None:
    env = k.KheperaAvoidEnv()
    with pytest.raises(k.ConfigError, match="takes no options"):
        env.reset(seed=0, options={"start": (0, 0, 0)})
    env.reset(seed=0, options={})


def test_render_without_a_mode_warns() -> None:
    env = k.KheperaAvoidEnv()
    env.reset(seed=0)
    with pytest.warns(UserWarning, match="without specifying any render mode"):
        assert env.render() is None


@pytest.mark.parametrize("action_type", ["discrete", "continuous"])
def test_the_env_deep_copies_mid_episode_and_pickles_between_steps(action_type: str) -> None:
    env = k.KheperaAvoidEnv(action_type=action_type)  # type: ignore[arg-type]
    env.reset(seed=11)
    env.action_space.seed(11)
    # Right after a reset, the pickle rebuilds the episode from its seed.
    fresh = pickle.loads(pickle.dumps(env))
    assert np.array_equal(fresh._core.observation(), env._core.observation())
    assert fresh.pose == env.pose
    for _ in range(15):
        env.step(env.action_space.sample())
    with pytest.raises(pickle.PicklingError, match="deepcopy"):
        pickle.dumps(env)
    clone = copy.deepcopy(env)
    assert np.array_equal(clone._core.observation(), env._core.observation())
    assert clone.pose == env.pose
    action = env.action_space.sample()
    a, b = copy.deepcopy(env), clone
    assert np.array_equal(a.step(action)[0], b.step(action)[0])
    # The reset generator continues identically too.
    assert np.array_equal(a.reset()[0], b.reset()[0])
    check_env(copy.deepcopy(env), skip_render_check=True)


def test_messages_say_0_to_24() -> None:
    with pytest.raises(k.InputError, match=r"\(0 to 24\)"):
        k._core.EnvCore().step(25)


def assert_same_info(ia: dict[str, Any], ib: dict[str, Any]) -> None:
    assert sorted(ia) == sorted(ib), (sorted(ia), sorted(ib))
    for key in ia:
        if isinstance(ia[key], dict):
            assert_same_info(ia[key], ib[key])
        elif ia[key].dtype == object:
            for x, y in zip(ia[key], ib[key], strict=True):
                assert (x is None and y is None) or np.array_equal(x, y), key
        else:
            assert ia[key].dtype == ib[key].dtype, key
            assert np.array_equal(ia[key], ib[key]), key


def assert_random_steps_alike(vec: Any, sync: Any, seed: int) -> None:
    """Ten steps of the same random actions (drawn from ``seed``) give the same values."""
    rng = np.random.default_rng(seed)
    for _ in range(10):
        actions = rng.integers(0, 25, size=3)
        a, b = vec.step(actions), sync.step(actions)
        for x, y in zip(a[:4], b[:4]):
            assert x.dtype == y.dtype and np.array_equal(x, y)
        assert_same_info(a[4], b[4])


def test_same_step_autoreset_equals_sync_value_for_value() -> None:
    from gymnasium.vector import AutoresetMode

    mode = AutoresetMode.SAME_STEP
    vec = gym.make_vec(k.ENV_ID, num_envs=3, max_episode_steps=4, autoreset_mode=mode)
    assert vec.metadata["autoreset_mode"] == mode
    sync = gym.make_vec(k.ENV_ID, num_envs=3, max_episode_steps=4, vectorization_mode="sync",
                        vector_kwargs={"autoreset_mode": mode})
    assert np.array_equal(vec.reset(seed=[1, 2, 3])[0], sync.reset(seed=[1, 2, 3])[0])
    assert_random_steps_alike(vec, sync, 0)


@pytest.mark.parametrize("mode", ["NextStep", "SameStep"])
def test_the_package_make_vec_takes_syncs_vector_kwargs(mode: str) -> None:
    """The same call as ``sync``'s, ``vector_kwargs`` and all, gives the same values."""
    kwargs = {"max_episode_steps": 4, "vector_kwargs": {"autoreset_mode": mode, "copy": True}}
    vec = k.make_vec(3, **kwargs)
    sync = gym.make_vec(k.ENV_ID, num_envs=3, vectorization_mode="sync", **kwargs)
    assert isinstance(vec.unwrapped, k.KheperaAvoidVectorEnv)
    assert vec.metadata["autoreset_mode"] == sync.metadata["autoreset_mode"]
    assert vec.metadata["autoreset_mode"].value == mode
    assert np.array_equal(vec.reset(seed=5)[0], sync.reset(seed=5)[0])
    assert_random_steps_alike(vec, sync, 1)
    # Gymnasium's own make_vec refuses the same call in this mode, before the env is built.
    with pytest.raises(gym.error.Error, match="vector_kwargs"):
        gym.make_vec(k.ENV_ID, num_envs=3, vectorization_mode="vector_entry_point", **kwargs)


def test_the_package_make_vec_refuses_unknown_vector_kwargs_saying_why() -> None:
    with pytest.raises(k.ConfigError, match=r"not \['shared_memory'\]"):
        k.make_vec(2, vector_kwargs={"shared_memory": True})
    with pytest.raises(k.ConfigError, match="'same'"):
        k.make_vec(2, vector_kwargs={"observation_mode": "different"})
    # An empty list of wrappers is no wrapper.
    assert k.make_vec(2, wrappers=[]).num_envs == 2


def test_disabled_autoreset_equals_sync_value_for_value() -> None:
    from gymnasium.vector import AutoresetMode

    mode = AutoresetMode.DISABLED
    vec = gym.make_vec(k.ENV_ID, num_envs=3, max_episode_steps=3, autoreset_mode=mode)
    sync = gym.make_vec(k.ENV_ID, num_envs=3, max_episode_steps=3, vectorization_mode="sync",
                        vector_kwargs={"autoreset_mode": mode})
    assert np.array_equal(vec.reset(seed=4)[0], sync.reset(seed=4)[0])
    actions = np.array([3, 12, 20])
    for _ in range(3):
        a, b = vec.step(actions), sync.step(actions)
        for x, y in zip(a[:4], b[:4]):
            assert np.array_equal(x, y)
        assert_same_info(a[4], b[4])
    assert a[3].all()
    for env in (vec, sync):
        with pytest.raises(AssertionError):
            env.step(actions)
    mask = np.array([True, False, True])
    a, b = vec.reset(options={"reset_mask": mask}), sync.reset(options={"reset_mask": mask})
    assert np.array_equal(a[0], b[0])
    assert_same_info(a[1], b[1])
    mask = np.array([False, True, False])
    a, b = vec.reset(seed=[None, 9, None], options={"reset_mask": mask}), sync.reset(
        seed=[None, 9, None], options={"reset_mask": mask}
    )
    assert np.array_equal(a[0], b[0])
    for _ in range(2):
        a, b = vec.step(actions), sync.step(actions)
        for x, y in zip(a[:4], b[:4]):
            assert np.array_equal(x, y)
        assert_same_info(a[4], b[4])


def test_an_unknown_autoreset_mode_is_a_config_error() -> None:
    with pytest.raises(k.ConfigError, match="autoreset_mode"):
        k.KheperaAvoidVectorEnv(num_envs=2, autoreset_mode="sometimes")
