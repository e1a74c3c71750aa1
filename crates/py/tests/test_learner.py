"""Learner: every learner of lab::learners, its model files and its parameters."""

from __future__ import annotations

import copy
import os
import pickle
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

import khepera_rl as k

TABULAR = {"qtable", "hamming1", "hamming2", "cluster", "dyna"}
SITUATIONS = np.random.default_rng(0).uniform(0.0, 1.0, size=(20, 8)).astype(np.float32)


def test_names_and_budgets() -> None:
    assert k.learner_names() == ["qtable", "hamming1", "hamming2", "cluster", "dyna", "qcon", "mlp", "som", "som-qvec"]
    assert k.paper_budget("som") == 100 and k.paper_budget("qtable") == 4000
    assert "Q-KOHON" in k.describe("som")


def test_act_and_learn(learner_name: str) -> None:
    learner = k.Learner(learner_name, seed=1)
    assert learner.name == learner_name and learner.iterations == 0
    for s in SITUATIONS:
        left, right = learner.act(s, explore=True)
        assert -10 <= left <= 10 and -10 <= right <= 10
        updates = learner.learn(s, (left, right), 1.0, SITUATIONS[0])
        assert isinstance(updates, int) and updates >= 0
    learner.learn(list(SITUATIONS[0]), 3, -1, SITUATIONS[1].astype(np.float64))
    assert learner.iterations == len(SITUATIONS) + 1
    memory = learner.memory()
    assert memory["kind"] in ("table", "connections") and memory["figure"] >= 0


def test_seeded_learners_are_reproducible(learner_name: str) -> None:
    a, b = k.Learner(learner_name, seed=3), k.Learner(learner_name, seed=3)
    assert [a.act(s, True) for s in SITUATIONS] == [b.act(s, True) for s in SITUATIONS]


def test_train(learner_name: str) -> None:
    learner = k.Learner(learner_name, seed=0)
    result = learner.train(arena="a4", iterations=60, test_moves=30, seed=0)
    summary = result.summary
    assert list(summary["phase"]) == ["learning", "test"]
    assert summary["avoidance_moves"][0] == 60 and summary["avoidance_moves"][1] == 30
    assert learner.iterations == 60
    assert len(result.curves["move"]) == 90
    assert 0.0 <= summary["l_plus"][0] <= 1.0


def test_save_load_round_trip(learner_name: str, tmp_path: Path) -> None:
    learner = k.Learner(learner_name, seed=2)
    learner.train(iterations=50, test_moves=10)
    path = tmp_path / f"{learner_name}.kmodel"
    learner.save(path)
    assert path.read_bytes()[:8] == b"KHEPMODL"
    loaded = k.Learner.load(str(path))
    assert loaded.name == learner_name and loaded.iterations == learner.iterations
    assert [loaded.act(s) for s in SITUATIONS] == [learner.act(s) for s in SITUATIONS]
    assert k.Learner.from_bytes(learner.to_bytes()).to_bytes() == learner.to_bytes()


def test_pickle_and_copy(learner_name: str) -> None:
    learner = k.Learner(learner_name, seed=4)
    learner.train(iterations=20, test_moves=5)
    for other in (pickle.loads(pickle.dumps(learner)), copy.deepcopy(learner), learner.copy()):
        assert other.to_bytes() == learner.to_bytes()
    clone = learner.copy()
    clone.train(iterations=20, test_moves=5)
    assert clone.iterations == 2 * learner.iterations


@pytest.mark.parametrize("learner_name", ["qtable", "som"])
def test_pickle_keeps_the_reflex(learner_name: str) -> None:
    learner = k.Learner(learner_name, seed=4, reflexes="braitenberg")
    learner.train(iterations=20, test_moves=5)
    bare = k.Learner.from_bytes(learner.to_bytes(), seed=4)
    # Where the learner knows nothing the reflex acts, so it and the same memory without the
    # reflex act differently there.
    unknown = [s for s in SITUATIONS if learner.act(s) != bare.act(s)]
    assert unknown
    for other in (pickle.loads(pickle.dumps(learner)), copy.deepcopy(learner)):
        assert other.seed == 4 and other.to_bytes() == learner.to_bytes()
        assert [other.act(s) for s in SITUATIONS] == [learner.act(s) for s in SITUATIONS]
    unpickled_bare = pickle.loads(pickle.dumps(bare))
    assert [unpickled_bare.act(s) for s in unknown] == [bare.act(s) for s in unknown]


def test_assess_reads_what_a_move_updates(learner_name: str) -> None:
    learner = k.Learner(learner_name, seed=2)
    s, action = SITUATIONS[3], (-6, 8)
    before = learner.assess(s, action)
    if learner_name == "mlp":
        assert before is None
        return
    assert before is not None
    learner.learn(s, action, -1.0, SITUATIONS[4])
    after = learner.assess(s, action)
    assert after is not None and isinstance(after[1], int)
    assert after[0] < before[0], "a punished move lowers its Q"
    if learner_name in TABULAR:
        q = learner.q_table()
        assert q is not None and q.flat[after[1]] == np.float32(after[0])
    if learner_name == "som":
        assert 0 <= after[1] < 16
        assert learner.weights()["q"][after[1]] == np.float32(after[0])
    if learner_name == "som-qvec":
        assert learner.weights()["q"].flat[after[1]] == np.float32(after[0])


def test_q_table_of_tabular_learners(learner_name: str) -> None:
    learner = k.Learner(learner_name)
    q = learner.q_table()
    if learner_name in TABULAR:
        assert q is not None and q.shape == (256, 25) and q.dtype == np.float32
        learner.train(iterations=100, test_moves=10)
        q = learner.q_table()
        assert q is not None and np.count_nonzero(q) > 0
        assert learner.memory()["non_null"] == np.count_nonzero(q)
        values = learner.q_values(SITUATIONS[0])
        assert values is not None and values.shape == (25,)
    else:
        assert q is None


def test_weights(learner_name: str) -> None:
    weights = k.Learner(learner_name).weights()
    assert all(isinstance(w, np.ndarray) for w in weights.values())
    if learner_name in TABULAR:
        assert set(weights) == {"q"}
    elif learner_name == "mlp":
        assert weights["hidden"].shape == (4, 9) and weights["output"].shape == (4, 12)
        assert weights["hidden"].size + weights["output"].size == 84
    elif learner_name == "qcon":
        assert weights["hidden"].shape[0] == 25 and weights["output"].shape[0] == 25
    elif learner_name == "som":
        assert weights["neurons"].shape == (16, 11) and weights["q"].shape == (16,)
        assert np.array_equal(weights["q"], weights["neurons"][:, 10])
    elif learner_name == "som-qvec":
        assert weights["prototypes"].shape == (16, 8) and weights["q"].shape == (16, 25)


def cli() -> str | None:
    root = Path(__file__).resolve().parents[3]
    for candidate in (os.environ.get("KHEPERA_CLI"), shutil.which("khepera")):
        if candidate:
            return candidate
    for profile in ("debug", "release"):
        path = root / "target" / profile / "khepera"
        if path.exists():
            return str(path)
    return None


def test_model_files_are_the_clis(tmp_path: Path) -> None:
    """Model files go both ways between Python and the CLI (when the CLI is built)."""
    binary = cli()
    if binary is None:
        pytest.skip("the khepera CLI is not built")
    path = tmp_path / "som.kmodel"
    learner = k.Learner("som", seed=0)
    learner.train(iterations=100, test_moves=10)
    learner.save(path)
    done = subprocess.run(
        [binary, "run", "--controller", "model", "--model", str(path), "--steps", "50", "--runs", "1"],
        capture_output=True,
        text=True,
    )
    assert done.returncode == 0, done.stderr
    saved = tmp_path / "cli.kmodel"
    done = subprocess.run(
        [binary, "train", "--learner", "qtable", "--iterations", "50", "--test-moves", "10",
         "--runs", "1", "--save", str(saved)],
        capture_output=True,
        text=True,
    )
    assert done.returncode == 0, done.stderr
    loaded = k.Learner.load(saved)
    assert loaded.name == "qtable" and loaded.iterations == 50


def test_readings_change_what_a_learner_updates() -> None:
    # One rewarded move: seen pairs replay only it; actions tried in its situation (an unseen
    # one staying there) fill the situation's row with gamma * max Q.
    s = np.zeros(8, dtype=np.float32)
    s[2] = s[3] = 0.8
    counts = {}
    for planning in ("seen-pairs", "actions-stay", "actions-like-real"):
        learner = k.Learner("dyna", seed=8, dyna_planning=planning)
        assert learner.learn(s, (10, 10), 1.0, np.zeros(8, dtype=np.float32)) == 11
        counts[planning] = learner.memory()["non_null"]
        back = k.Learner.from_bytes(learner.to_bytes())
        assert back.to_bytes() == learner.to_bytes()
    assert counts["seen-pairs"] == 1 and counts["actions-like-real"] == 1
    assert counts["actions-stay"] >= 10
    wide = k.Learner("cluster", seed=1, cluster_forward="all-fewer")
    s[7] = 0.8  # three obstacles: 7 strict subsets
    assert wide.learn(s, (10, 10), 1.0, np.zeros(8, dtype=np.float32)) == 8
    assert k.Learner("cluster", seed=1).learn(s, (10, 10), 1.0, np.zeros(8, dtype=np.float32)) == 4
    with pytest.raises(k.ConfigError, match="`dyna_planning` = 'nope': unknown variant"):
        k.Learner("dyna", dyna_planning="nope")
    with pytest.raises(k.ConfigError, match="cluster_spread"):
        k.Learner("cluster", cluster_spread="nope")


def test_noise_and_rounding_reach_the_simulator() -> None:
    quiet = k.run("braitenberg", seeds=[1, 2], steps=300, sensor_gain_noise=0.0, sensor_offset_noise=0.0)
    noisy = k.run("braitenberg", seeds=[1, 2], steps=300, sensor_gain_noise=0.1)
    assert not np.array_equal(quiet.summary["distance_mm"], noisy.summary["distance_mm"])
    again = k.run("braitenberg", seeds=[1, 2], steps=300, sensor_gain_noise=0.1)
    assert np.array_equal(noisy.summary["distance_mm"], again.summary["distance_mm"])
    with pytest.raises(k.ConfigError, match="noise"):
        k.run("braitenberg", seeds=[1], steps=10, wheel_noise=1.5)
    with pytest.raises(k.ConfigError, match="braitenberg_rounding"):
        k.run("braitenberg", seeds=[1], steps=10, braitenberg_rounding="up")
