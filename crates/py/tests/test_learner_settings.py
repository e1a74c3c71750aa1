"""Learner's robot_model= and recipe=: the robot it learns for and the remedies it learns with."""

from __future__ import annotations

import pickle
from pathlib import Path

import numpy as np
import pytest

import khepera_rl as k


def trained(tmp_path: Path, name: str, learner: k.Learner, **train: str) -> bytes:
    """The model file `learner` saves after a short training."""
    learner.train(iterations=300, test_moves=20, **train)
    path = tmp_path / f"{name}.kmodel"
    learner.save(path)
    return path.read_bytes()


def test_an_epuck_learner_learns_and_saves_for_the_epuck(tmp_path: Path) -> None:
    epuck = k.Learner("qtable", seed=4, robot_model="epuck")
    khepera = k.Learner("qtable", seed=4)
    assert (epuck.robot_model, khepera.robot_model) == ("epuck", "khepera1")
    epuck_file = trained(tmp_path, "epuck", epuck)
    trained(tmp_path, "khepera", khepera)
    # The e-puck's simulator (sensors, body, wheels) gives other moves to learn from.
    epuck_q, khepera_q = epuck.q_table(), khepera.q_table()
    assert epuck_q is not None and khepera_q is not None
    assert not np.array_equal(epuck_q, khepera_q)
    path = tmp_path / "epuck.kmodel"
    with pytest.raises(k.ModelError, match="epuck"):
        k.Learner.load(path)
    loaded = k.Learner.load(path, robot_model="epuck")
    assert loaded.robot_model == "epuck"
    assert loaded.to_bytes() == epuck_file
    np.testing.assert_array_equal(loaded.q_table(), epuck_q)
    other = k.Learner.load(path, allow_other_robot=True)
    assert other.robot_model == "khepera1"
    with pytest.raises(k.ModelError, match="khepera1"):
        k.Learner.load(tmp_path / "khepera.kmodel", robot_model="epuck")
    # A pickled learner is its model file, which names its robot.
    assert pickle.loads(pickle.dumps(epuck)).robot_model == "epuck"
    with pytest.raises(k.ConfigError, match="robot_model"):
        k.Learner("qtable", robot_model="khepera9")


def test_the_reflex_has_the_robots_weights() -> None:
    situations = np.random.default_rng(0).uniform(0.0, 1.0, size=(50, 8)).astype(np.float32)
    acts = {
        robot: k.Learner("qtable", seed=1, reflexes="braitenberg", robot_model=robot).act(situations)
        for robot in ("khepera1", "epuck")
    }
    assert not np.array_equal(acts["khepera1"], acts["epuck"])
    # Without the reflex, an untrained learner's commands do not depend on the robot.
    bare = [k.Learner("qtable", seed=1, robot_model=r).act(situations) for r in ("khepera1", "epuck")]
    np.testing.assert_array_equal(bare[0], bare[1])
    # A pickled e-puck learner keeps the e-puck's reflex.
    epuck = k.Learner("qtable", seed=1, reflexes="braitenberg", robot_model="epuck")
    np.testing.assert_array_equal(pickle.loads(pickle.dumps(epuck)).act(situations), acts["epuck"])


def test_the_forward_recipe_is_its_three_remedies(tmp_path: Path) -> None:
    recipe = trained(tmp_path, "recipe", k.Learner("qtable", seed=3, recipe="forward"))
    by_hand = trained(
        tmp_path,
        "by-hand",
        k.Learner("qtable", seed=3, reflexes="braitenberg"),
        forbid="shuttle",
        reward="forward-escape",
    )
    assert recipe == by_hand
    in_train = trained(
        tmp_path, "in-train", k.Learner("qtable", seed=3, reflexes="braitenberg"), recipe="forward"
    )
    assert in_train == by_hand
    paper = trained(tmp_path, "paper", k.Learner("qtable", seed=3))
    assert paper != recipe
    # A remedy given beside the recipe replaces the recipe's.
    paper_reward = trained(
        tmp_path,
        "paper-reward",
        k.Learner("qtable", seed=3, reflexes="braitenberg"),
        forbid="shuttle",
    )
    assert trained(tmp_path, "recipe-paper", k.Learner("qtable", seed=3, recipe="forward"),
                   recipe="paper", forbid="shuttle") == paper_reward
    with pytest.raises(k.ConfigError, match="recipe"):
        k.Learner("qtable", recipe="backward")
    with pytest.raises(k.ConfigError, match="recipe"):
        k.Learner("qtable").train(iterations=1, test_moves=0, recipe="backward")


def test_run_refuses_a_learner_of_another_robot() -> None:
    epuck = k.Learner("qtable", seed=2, robot_model="epuck")
    with pytest.raises(k.ModelError, match="epuck.*khepera1.*robot_model=\"epuck\""):
        k.run(epuck, seeds=[0], steps=50)
    ran = k.run(epuck, seeds=[0], steps=50, robot_model="epuck")
    assert list(ran["seed"]) == [0] and list(ran["phase"]) == ["run"]
