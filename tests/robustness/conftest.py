"""Fixtures of the robustness suite."""
from __future__ import annotations

import pytest


@pytest.fixture
def no_simulation(monkeypatch):
    """Any simulation started fails the test: a refusal must come before it."""
    import bridgetrain.simulation

    def forbidden(*args, **kwargs):
        raise AssertionError("a simulation was started before the input was refused")

    monkeypatch.setattr(bridgetrain.simulation, "run", forbidden)
