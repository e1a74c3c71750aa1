"""Shared fixtures of the khepera_rl tests (run against the installed wheel)."""

from __future__ import annotations

import signal
from collections.abc import Iterator

import pytest

import khepera_rl


@pytest.fixture(autouse=True, scope="session")
def sigint_raises_keyboard_interrupt() -> Iterator[None]:
    """Python's own SIGINT handler, for the Ctrl-C tests and the commands they stop.

    A suite started in the background by a script (``cmd &``) inherits SIGINT ignored: Python
    then installs no handler (``_thread.interrupt_main`` does nothing) and every child process
    inherits the ignore too (a SIGINT never stops it)."""
    if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:
        signal.signal(signal.SIGINT, signal.default_int_handler)
    yield


@pytest.fixture(params=khepera_rl.learner_names())
def learner_name(request: pytest.FixtureRequest) -> str:
    """Every learner name."""
    return str(request.param)
