"""run(): lab::experiment's runs and trainings as plain dicts of numpy arrays."""

from __future__ import annotations

import _thread
import threading
import time

import numpy as np
import pandas as pd
import pytest

import khepera_rl as k


def assert_table(table: dict[str, np.ndarray]) -> int:
    lengths = {len(v) for v in table.values()}
    assert len(lengths) == 1, {c: len(v) for c, v in table.items()}
    assert all(isinstance(v, np.ndarray) for v in table.values())
    return lengths.pop()


@pytest.mark.parametrize("controller", ["braitenberg", "random"])
def test_fixed_controllers(controller: str) -> None:
    result = k.run(controller, seeds=[0, 1, 2], steps=300)
    assert isinstance(result, k.RunResults)
    assert assert_table(result.summary) == 3
    summary = pd.DataFrame(result.summary)
    assert list(summary["seed"]) == [0, 1, 2]
    assert (summary["steps"] == 300).all() and (summary["phase"] == "run").all()
    assert summary["memory"].isna().all()
    curves = pd.DataFrame(result.curves)
    assert len(curves) == summary["avoidance_moves"].sum()
    last = curves.groupby("seed").last()
    assert np.allclose(last["l_plus"], summary["l_plus"])
    assert assert_table(result.traces) == 0


def test_runs_are_reproducible_and_seeded() -> None:
    a = k.run("random", seeds=[4, 5], steps=200)
    b = k.run("random", seeds=[4, 5], steps=200)
    pd.testing.assert_frame_equal(pd.DataFrame(a.summary), pd.DataFrame(b.summary))
    pd.testing.assert_frame_equal(pd.DataFrame(a.curves), pd.DataFrame(b.curves))
    c = k.run("random", seeds=[6], steps=200)
    assert c.summary["distance_mm"][0] != a.summary["distance_mm"][0]


def test_training_a_learner_per_seed() -> None:
    result = k.run("som", seeds=[0, 1], test_moves=50)
    summary = pd.DataFrame(result.summary)
    assert list(summary["phase"]) == ["learning", "test"] * 2
    assert list(summary["avoidance_moves"]) == [100, 50, 100, 50]
    assert (summary["memory"] == 176).all()
    assert (summary.loc[summary["phase"] == "learning", "updates"] > 0).all()
    assert len(pd.DataFrame(result.curves)) == 300


def test_a_trained_learner_as_controller() -> None:
    learner = k.Learner("qtable", seed=0)
    learner.train(iterations=200, test_moves=10)
    result = k.run(learner, seeds=[0, 1], steps=100, record_trace=True)
    summary = result.summary
    assert list(summary["name"]) == ["qtable", "qtable"]
    traces = pd.DataFrame(result.traces)
    assert len(traces) == 2 * 101
    assert learner.iterations == 200  # run() works on copies


def test_learning_matches_learner_train() -> None:
    a = k.run("dyna", seeds=[3], iterations=80, test_moves=20)
    b = k.Learner("dyna", seed=3, horizon=80).train(iterations=80, test_moves=20, seed=3)
    for c in ("l_plus", "l_minus", "g", "distance_mm", "updates"):
        assert np.array_equal(a.summary[c], b.summary[c]), c


def test_ctrl_c_interrupts_a_long_call() -> None:
    timer = threading.Timer(0.3, _thread.interrupt_main)
    start = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        k.run("dyna", seeds=list(range(200)), iterations=20_000, test_moves=1000)
    timer.cancel()
    assert time.monotonic() - start < 10.0


def test_other_threads_run_during_a_long_call() -> None:
    ticks = []
    stop = threading.Event()

    def tick() -> None:
        while not stop.is_set():
            ticks.append(1)
            time.sleep(0.001)

    thread = threading.Thread(target=tick)
    thread.start()
    k.run("qtable", seeds=list(range(8)))
    stop.set()
    thread.join()
    assert len(ticks) > 3
