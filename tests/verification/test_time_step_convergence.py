"""Convergence in the time step of a multibody crossing (issue 13): one loaded wagon over the
default span at 80 km/h from its run-in, at the default 1 ms step against 0.5 ms. Independent
reference: the same model at half the step (the implicit integrator is second-order accurate, so
the 1 ms error is about 4/3 of the difference). Tolerances: the issue's accuracy goal, 2 % for the
EN deck acceleration and the wheel unloading, and 0.1 % for the deck deflection (quasi-static,
converged far below it: measured +0.00 %). Measured: EN acceleration +0.006 %, dQ/Q +0.017 %, deflection +0.001 %.
Before the rail-side contact points were placed at the end-of-step x (they lagged v h behind the
wheels), dQ/Q was +19 % at 1 ms against 0.5 ms here: this test fails then."""
from __future__ import annotations

import pytest

import bridgetrain as bt


@pytest.fixture(scope="module")
def runs():
    out = {}
    for h in (1e-3, 5e-4):
        r = bt.run(bt.Case.from_dict({"train": {"kind": "freight", "wagons": 1}, "motion": {"speed": "80 km/h"},
                                      "solver": {"time_step": h}}))
        assert r.ok, r.message
        out[h] = r.summary
    return out


@pytest.mark.parametrize("metric, tolerance", [("max_acceleration_en1990", 0.02), ("max_wheel_unloading", 0.02),
                                               ("max_deflection", 1e-3)])
def test_default_step_within_the_goal_of_half_the_step(runs, metric, tolerance):
    assert runs[1e-3][metric] == pytest.approx(runs[5e-4][metric], rel=tolerance)
