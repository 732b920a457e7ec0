"""Exception family of bridgetrain.

``ConfigError`` and ``ParameterError`` are bad input: they are raised before any simulation
starts, name the key, the value and what is allowed, and make the CLI exit with code 2.
``SolverError`` is a run that failed while integrating; it carries the simulated time reached.
"""
from __future__ import annotations

import difflib


class BridgetrainError(Exception):
    """Base class of all bridgetrain errors."""


class ConfigError(BridgetrainError, ValueError):
    """Bad input: an unknown key, a wrong type, a value out of range, an unreadable file."""

    def __init__(self, key: str, value, allowed: str, hint: str = ""):
        self.key, self.value, self.allowed = key, value, allowed
        text = f"{key} = {value!r}: {allowed}"
        if hint:
            text += f" ({hint})"
        super().__init__(text)


class ParameterError(ConfigError):
    """A physically inconsistent parameter combination (raised by model constructors)."""


class SolverError(BridgetrainError, RuntimeError):
    """A run that failed during time integration.

    Attributes
    ----------
    time_reached : float
        Simulated time [s] at which the solver gave up.
    """

    def __init__(self, message: str, time_reached: float):
        self.time_reached = float(time_reached)
        super().__init__(f"{message} (failed at t = {self.time_reached:.6g} s)")


def closest(name: str, valid) -> str:
    """Return 'did you mean ...' text for an unknown name, or a list of the valid ones."""
    valid = sorted(valid)
    match = difflib.get_close_matches(name, valid, n=1, cutoff=0.5)
    if match:
        return f"did you mean {match[0]!r}?"
    return "valid: " + ", ".join(valid)
