"""A hard time limit for one test example, enforced from outside the call.

``time_limit(s)`` arms SIGALRM: when ``s`` seconds pass, the handler raises :class:`ExampleTimeout`
in the running code (a pure-Python loop cannot escape it; the timer re-fires every 0.25 s in case
a handler swallows the first). Hypothesis records the timeout as a failing example, shrinks it and
keeps it in its database. The whole-test bound is pytest-timeout's (``timeout`` in pyproject.toml),
which also covers code that never returns to the interpreter.
"""

from __future__ import annotations

import contextlib
import signal

__all__ = ["EXAMPLE_LIMIT_S", "ExampleTimeout", "time_limit"]

EXAMPLE_LIMIT_S = 2.0
"""The most one fuzz example may take (a reader's work on a small input is milliseconds), s."""


class ExampleTimeout(Exception):
    """One example ran over its time limit."""


@contextlib.contextmanager
def time_limit(seconds: float):
    """Raise :class:`ExampleTimeout` inside the block once ``seconds`` have passed (main thread only)."""

    def _expired(signum, frame):
        raise ExampleTimeout(f"the example ran over {seconds:g} s")

    previous = signal.signal(signal.SIGALRM, _expired)
    signal.setitimer(signal.ITIMER_REAL, seconds, 0.25)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0.0)
        signal.signal(signal.SIGALRM, previous)
