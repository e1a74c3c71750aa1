"""Section 8's remedies from Python: forbidden sequences, the forward reward rule, reflexes."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import khepera_rl as k

FORWARD = k.action_index(5, 5)
BACKWARD = k.action_index(-5, -5)


def rewards(**kwargs: str) -> tuple[list[float], list[float], list[np.ndarray]]:
    env = k.KheperaAvoidEnv(random_start=False, **kwargs)  # type: ignore[arg-type]
    obs, _ = env.reset(seed=5)
    seen, rs, l_minus = [obs], [], []
    for action in [FORWARD, BACKWARD, FORWARD, BACKWARD]:
        obs, r, _, _, info = env.step(action)
        seen.append(obs)
        rs.append(float(r))
        l_minus.append(float(info["l_minus"]))
    return rs, l_minus, seen


def test_a_forbidden_shuttle_is_reinforced_minus_one_and_measured_as_before() -> None:
    plain, plain_l_minus, plain_obs = rewards()
    forbidden, l_minus, obs = rewards(forbid="shuttle")
    # The same moves (the reward does not steer the robot) and the same indicators.
    assert all(np.array_equal(a, b) for a, b in zip(plain_obs, obs))
    assert l_minus == plain_l_minus
    # Section 1.2 rewards backing away; each reversal is punished (the first forward move
    # follows the forward behaviour's: no reversal).
    assert plain == [0.0, 1.0, 0.0, 1.0]
    assert forbidden == [0.0, -1.0, -1.0, -1.0]


def test_the_forward_rule_does_not_reward_backing_away() -> None:
    forward, _, _ = rewards(reward="forward")
    assert forward == [0.0, 0.0, 0.0, 0.0]


def test_a_bad_forbidden_sequence_file_names_line_and_field(tmp_path: Path) -> None:
    path = tmp_path / "bad.toml"
    path.write_text('[[sequence]]\nmoves = ["forward", "sideways"]\n')
    with pytest.raises(k.ConfigError, match=r"bad.toml:2: sequence\[0\].moves\[1\]: unknown move"):
        k.KheperaAvoidEnv(forbid=str(path))
    with pytest.raises(k.ConfigError, match="unknown move"):
        k.compare(["qtable"], runs=1, budget=50, forbid=str(path))
    with pytest.raises(k.ConfigError, match="`reflexes`"):
        k.Learner("qtable", reflexes="instinct")


def test_a_reflex_acts_where_the_learner_knows_nothing() -> None:
    learner = k.Learner("qtable", seed=3, reflexes="braitenberg")
    situation = np.array([0.9, 0, 0, 0, 0, 0, 0, 0], dtype=np.float32)
    # Figure 3 on sensor 1 at 0.9: (10, -5.3) on the action grid.
    assert learner.act(situation) == (10, -5)
    plain = learner.copy()
    results = learner.train(iterations=100, test_moves=50, forbid="shuttle", reward="forward")
    assert results.summary.num_rows == 2
    plain.train(iterations=100, test_moves=50)
    assert learner.to_bytes() != plain.to_bytes(), "forbid and reward change what is learned"


def test_compare_takes_the_remedies() -> None:
    plain = k.compare(["qtable"], runs=2, budget=300, curves=False)
    remedied = k.compare(
        ["qtable"], runs=2, budget=300, curves=False, forbid="shuttle", reflexes="braitenberg"
    )
    assert list(remedied.rows["learner"]) == ["qtable", "braitenberg", "random"]
    # The references are driven and measured as before; the learner is taught otherwise.
    rows, remedied_rows = plain.rows.to_pandas(), remedied.rows.to_pandas()
    assert rows.iloc[1:].equals(remedied_rows.iloc[1:])
    cells, remedied_cells = plain.cells.to_pandas(), remedied.cells.to_pandas()
    assert not cells.iloc[:2].equals(remedied_cells.iloc[:2])


def test_the_forward_recipe_is_its_three_remedies() -> None:
    def cells(**kwargs: str) -> object:
        return k.compare(["qtable"], runs=2, budget=300, curves=False, **kwargs).cells.to_pandas()

    paper = cells()
    forward = cells(recipe="forward")
    by_hand = cells(forbid="shuttle", reward="forward-escape", reflexes="braitenberg")
    assert forward.equals(by_hand)  # type: ignore[attr-defined]
    assert not forward.equals(paper)  # type: ignore[attr-defined]
    assert cells(recipe="paper").equals(paper)  # type: ignore[attr-defined]
    # A remedy given replaces the recipe's value of it.
    assert cells(recipe="forward", reward="forward").equals(  # type: ignore[attr-defined]
        cells(forbid="shuttle", reward="forward", reflexes="braitenberg")
    )
    ran = k.run("qtable", seeds=[3], iterations=300, test_moves=50, recipe="forward")
    hand = k.run("qtable", seeds=[3], iterations=300, test_moves=50, forbid="shuttle",
                 reward="forward-escape", reflexes="braitenberg")
    assert ran.to_pandas().equals(hand.to_pandas())
    with pytest.raises(k.ConfigError, match="recipe"):
        k.run("qtable", seeds=[3], iterations=10, recipe="fast")


def test_run_and_compare_simulate_the_robot_model_asked_for() -> None:
    def ran(**kwargs: str) -> object:
        return k.run("braitenberg", seeds=[1, 2], steps=300, **kwargs).to_pandas()

    khepera = ran()
    assert ran(robot_model="khepera1").equals(khepera)  # type: ignore[attr-defined]
    assert not ran(robot_model="epuck").equals(khepera)  # type: ignore[attr-defined]
    epuck = k.compare(["qtable"], runs=2, budget=200, curves=False, robot_model="epuck")
    plain = k.compare(["qtable"], runs=2, budget=200, curves=False)
    assert list(epuck.rows["learner"]) == ["qtable", "braitenberg", "random"]
    assert not epuck.cells.to_pandas().equals(plain.cells.to_pandas())
    with pytest.raises(k.ConfigError, match="robot_model"):
        ran(robot_model="khepera3")
