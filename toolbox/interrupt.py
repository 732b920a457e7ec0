"""Ctrl-C as a request, not an exception: while a command runs, SIGINT only sets a flag.

Exudyn turns an exception raised inside its calls or callbacks into its own error (a run would
be recorded as failed), so the KeyboardInterrupt is never raised asynchronously. The solver's
pre-step stops the run at the next step (``stop_now``) and the system layer raises
KeyboardInterrupt after it; a study finishes the run in flight and stops after it
(``stop_after_run``), a second Ctrl-C stops that run too. Off the main thread nothing changes.
"""
from __future__ import annotations

import contextlib
import signal

_state = {"requests": 0, "finish_run": False}


def _handler(_signum, _frame) -> None:
    _state["requests"] += 1


@contextlib.contextmanager
def deferred(finish_run_in_flight: bool = False):
    """Ctrl-C sets a request for the duration (``finish_run_in_flight``: the first one lets the
    run in flight finish, as a study wants)."""
    try:
        previous = signal.signal(signal.SIGINT, _handler)
    except ValueError:          # not the main thread
        yield
        return
    saved = dict(_state)
    _state.update(requests=0, finish_run=finish_run_in_flight)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
        _state.update(saved)


def stop_now() -> bool:
    """The run in flight should stop at its next step."""
    return _state["requests"] >= (2 if _state["finish_run"] else 1)


def stop_after_run() -> bool:
    """No further run should start."""
    return _state["requests"] >= 1


def ignore_in_workers() -> None:
    """Process-pool initializer: workers leave Ctrl-C to the parent (it stops the study)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
