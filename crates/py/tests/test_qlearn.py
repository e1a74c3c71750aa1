"""The no_std core through Python: reinforcement, situations, the action set."""

from __future__ import annotations

import numpy as np
import pytest

import khepera_rl as k


def front(total: float) -> list[float]:
    return [total / 6] * 6 + [0.0, 0.0]


def test_reinforcement_function_is_the_papers() -> None:
    assert k.reinforce(front(1.0), front(0.85)) == 1
    assert k.reinforce(front(1.0), front(0.95)) == 0
    assert k.reinforce(front(1.0), front(1.2)) == 0
    assert k.reinforce(front(3.5), front(3.0)) == -1
    assert k.reinforce([0.0] * 8, [0.0] * 6 + [1.0, 1.0]) == -1


def test_check_situation() -> None:
    k.check_situation(np.zeros(8, dtype=np.float32))
    k.check_situation(np.ones(8, dtype=np.float64))
    k.check_situation([0.5] * 8)
    with pytest.raises(k.InputError, match="sensor 3"):
        k.check_situation([0.0, 0.0, 0.0, np.nan, 0.0, 0.0, 0.0, 0.0])
    with pytest.raises(k.InputError, match="outside"):
        k.check_situation([0.0] * 7 + [-0.1])


def test_action_table() -> None:
    table = k.action_table()
    assert table.shape == (k.ACTIONS, 2) == (25, 2)
    assert table.dtype == np.int16
    assert tuple(table[0]) == (-10, -10)
    assert tuple(table[12]) == (0, 0)
    assert tuple(table[24]) == (10, 10)
    assert tuple(table[5 * 4 + 0]) == (10, -10)
    assert k.SENSORS == 8
