"""Shared fixtures of the khepera_rl tests (run against the installed wheel)."""

from __future__ import annotations

import pytest

import khepera_rl


@pytest.fixture(params=khepera_rl.learner_names())
def learner_name(request: pytest.FixtureRequest) -> str:
    """Every learner name."""
    return str(request.param)
