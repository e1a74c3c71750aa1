"""The keyword settings of run, Learner.train, compare and judge: khepera_lab::settings' types,
shared with the command line. Each keyword still works, an unknown one is a TypeError naming
it, a bad value a ConfigError naming its setting, and the same settings give the CLI's
numbers."""

from __future__ import annotations

import csv
import pathlib
from typing import Any, Callable

import numpy as np
import pytest

import khepera_rl as k

SMALL = {"runs": 2, "budget": 200, "every": 50, "test_moves": 10, "curves": False}


def test_compare_takes_every_reading_noise_and_remedy_keyword() -> None:
    plain = k.compare(["cluster"], **SMALL).cells.to_pandas()  # type: ignore[arg-type]
    shared = k.compare(
        ["cluster"], cluster_spread="share", cluster_forward="all-fewer",
        cluster_motion="net-translation", **SMALL,  # type: ignore[arg-type]
    ).cells.to_pandas()
    assert list(shared["subject"]) == ["cluster"] * 2 + ["braitenberg"] * 2 + ["random"] * 2
    # The readings reach the learner, and only the learner: the references are unchanged.
    references = plain["kind"] == "reference"
    assert shared[references].equals(plain[references])
    assert not shared[~references].equals(plain[~references])
    noisy = k.compare(["qtable"], wheel_noise=0.1, sensor_gain_noise=0.1,
                      sensor_offset_noise=0.01, braitenberg_rounding="toward-zero",
                      horizon="budget", min_travel=0, recipe="forward", reward="forward",
                      **SMALL)  # type: ignore[arg-type]
    assert noisy.config["horizon"] == "budget" and noisy.config["min_travel"] == 0.0


def test_numpy_values_and_paths_are_taken_as_their_python_values(tmp_path: pathlib.Path) -> None:
    by_python = k.compare(["qtable"], runs=2, budget=100, seed=3, curves=False)
    by_numpy = k.compare(
        ["qtable"], runs=np.int64(2), budget=np.uint32(100), seed=np.int32(3),  # type: ignore[arg-type]
        curves=False,
    )
    assert by_python.cells.to_pandas().equals(by_numpy.cells.to_pandas())
    seeds = np.arange(2, dtype=np.uint64)
    ran = k.run("braitenberg", seeds=seeds, steps=50)  # type: ignore[arg-type]
    assert list(ran["seed"]) == [0, 1]
    assert list(k.run("braitenberg", seeds=(0, 1), steps=50)["seed"]) == [0, 1]
    arena = pathlib.Path(k.__file__).parent  # any os.PathLike reaches the arena loader
    with pytest.raises(k.KheperaError):
        k.judge("braitenberg", arena=arena / "no-such-arena.toml")


CALLS: list[tuple[str, Callable[..., Any]]] = [
    ("compare", lambda **kw: k.compare(["qtable"], **kw)),
    ("judge", lambda **kw: k.judge("braitenberg", **kw)),
    ("run", lambda **kw: k.run("braitenberg", **kw)),
    ("train", lambda **kw: k.Learner("qtable").train(**kw)),
    ("Learner", lambda **kw: k.Learner("qtable", **kw)),
]


@pytest.mark.parametrize(("name", "call"), CALLS)
def test_an_unknown_keyword_is_a_type_error_naming_it(name: str, call: Callable[..., Any]) -> None:
    unexpected = rf"{name}\(\) got an unexpected keyword argument 'cluster_sprad'"
    with pytest.raises(TypeError, match=unexpected):
        call(cluster_sprad="share")


def test_a_keyword_of_another_command_is_unknown_there() -> None:
    with pytest.raises(TypeError, match="'every'"):
        k.judge("braitenberg", every=10)
    with pytest.raises(TypeError, match="'runs'"):
        k.run("braitenberg", runs=3)
    with pytest.raises(TypeError, match="'cluster_spread'"):
        k.Learner("qtable").train(cluster_spread="share")


@pytest.mark.parametrize(
    ("call", "field"),
    [
        (lambda: k.compare(["qtable"], runs="many"), "runs"),
        (lambda: k.compare(["qtable"], runs=0), "runs"),
        (lambda: k.compare(["qtable"], runs=-1), "runs"),
        (lambda: k.compare(["qtable"], budget=1.5), "budget"),
        (lambda: k.compare(["qtable"], cluster_spread="sideways"), "cluster_spread"),
        (lambda: k.compare(["qtable"], min_travel=2), "min_travel"),
        (lambda: k.compare(["qtable"], horizon="never"), "horizon"),
        (lambda: k.compare(["qtable"], wheel_noise=1.5), "wheel_noise"),
        (lambda: k.compare(["qtable"], seconds_per_move=0.0), "seconds_per_move"),
        (lambda: k.judge("braitenberg", test_moves=0), "test_moves"),
        (lambda: k.judge("braitenberg", max_collisions=-0.5), "max_collisions"),
        (lambda: k.run("braitenberg", seeds=[]), "seeds"),
        (lambda: k.run("braitenberg", seeds=[-1]), "seeds"),
        (lambda: k.run("qtable", max_steps_per_move=0), "max_steps_per_move"),
        (lambda: k.Learner("qtable").train(iterations="ten"), "iterations"),
        (lambda: k.Learner("qtable").train(recipe="fast"), "recipe"),
        (lambda: k.Learner("cluster", cluster_spread="sideways"), "cluster_spread"),
        (lambda: k.Learner("qtable", reflexes="instinct"), "reflexes"),
    ],
)
def test_a_bad_value_is_a_config_error_naming_its_setting(
    call: Callable[[], Any], field: str
) -> None:
    with pytest.raises(k.ConfigError, match=f"`{field}`"):
        call()


def test_a_learner_takes_the_readings_of_compare() -> None:
    def trained(**kw: str) -> Any:
        learner = k.Learner("cluster", seed=4, **kw)  # type: ignore[arg-type]
        learner.train(iterations=200, test_moves=10)
        return learner.q_table()
    plain, shared = trained(), trained(cluster_spread="share")
    assert np.array_equal(plain, trained(cluster_spread="target"))
    assert not np.array_equal(plain, shared)



def test_a_reflex_given_replaces_the_recipes_even_tabula_rasa() -> None:
    situations = np.array([[0.9, 0.8, 0.0, 0.0, 0.0, 0.0, 0.3, 0.0],
                           [0.0, 0.0, 0.2, 0.9, 0.9, 0.1, 0.0, 0.0],
                           [0.0, 0.0, 0.0, 0.0, 0.5, 0.9, 0.0, 0.4]], dtype=np.float32)

    def acts(**kw: str) -> Any:
        return k.Learner("qtable", **kw).act(situations).tolist()  # type: ignore[arg-type]

    assert acts(recipe="forward") == acts(reflexes="braitenberg")
    assert acts(recipe="forward", reflexes="none") == acts()
    assert acts(reflexes="braitenberg") != acts()


def test_the_defaults_are_the_documented_ones() -> None:
    defaults = k._core.settings_defaults("compare")
    assert defaults["runs"] == 30 and defaults["budget"] == 5000 and defaults["seed"] == 1
    assert defaults["cluster_spread"] == "target" and defaults["horizon"] == "paper"
    assert defaults["recipe"] == "paper" and defaults["reward"] is None
    assert set(k._core.settings_defaults("judge")) <= set(defaults)
    with pytest.raises(k.ConfigError):
        k._core.settings_defaults("sweep")


def test_the_same_settings_give_the_clis_numbers(tmp_path: pathlib.Path) -> None:
    from cli import khepera

    path = tmp_path / "c.csv"
    khepera("compare", "--learners", "cluster,dyna", "--runs", "2", "--budget", "150",
            "--every", "25", "--test-moves", "20", "--seed", "5", "--min-travel", "0.2",
            "--cluster-spread", "share", "--dyna-planning", "actions-stay",
            "--wheel-noise", "0.08", "--recipe", "forward", "--reward", "forward",
            "--csv", str(path))
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    cells = k.compare(["cluster", "dyna"], runs=2, budget=150, every=25, test_moves=20, seed=5,
                      min_travel=0.2, cluster_spread="share", dyna_planning="actions-stay",
                      wheel_noise=0.08, recipe="forward", reward="forward", curves=False).cells
    assert len(rows) == cells.num_rows == 8
    for i, row in enumerate(rows):
        assert (row["subject"], int(row["seed"])) == (cells["subject"][i], cells["seed"][i])
        for name in ("moves", "updates", "steps"):
            assert int(row[name]) == cells[name][i], (i, name)
