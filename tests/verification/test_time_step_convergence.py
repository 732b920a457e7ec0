"""Convergence in the time step of a multibody crossing (issue 13): one loaded wagon over the
default span at 80 km/h from its run-in, at the default step (1.5 ms for a freight train on a
smooth track, within 1/(8 f_contact) = 1.78 ms) against half of it. Independent reference: the
same model at half the step (the implicit integrator is second-order accurate, so the default
step's error is about 4/3 of the difference). Tolerances: the issue's accuracy goal, 2 % for the
EN deck acceleration and the wheel unloading, and 0.1 % for the deck deflection (quasi-static,
converged far below it). Measured at 1.5 / 0.75 ms: EN acceleration +0.003 %, dQ/Q
+0.051 %, deflection -0.000 % (at 1 / 0.5 ms, before the rigid cargo: +0.006 %, +0.017 %, +0.001 %).
Before the rail-side contact points were placed at the end-of-step x (they lagged v h behind the
wheels), dQ/Q was +19 % at 1 ms against 0.5 ms here: this test fails then."""
from __future__ import annotations

import pytest

import bridgetrain as bt


@pytest.fixture(scope="module")
def runs():
    raw = {"train": {"kind": "freight", "wagons": 1}, "motion": {"speed": "80 km/h"}}
    default = bt.Case.from_dict(raw)
    assert default.config["solver"]["time_step"] == 1.5e-3      # what the docstring's figures are for
    out = {}
    for name, case in (("default", default), ("half", bt.Case.from_dict({**raw, "solver": {"time_step": 7.5e-4}}))):
        r = bt.run(case)
        assert r.ok, r.message
        out[name] = r.summary
    return out


@pytest.mark.parametrize("metric, tolerance", [("max_acceleration_en1990", 0.02), ("max_wheel_unloading", 0.02),
                                               ("max_deflection", 1e-3)])
def test_default_step_within_the_goal_of_half_the_step(runs, metric, tolerance):
    assert runs["default"][metric] == pytest.approx(runs["half"][metric], rel=tolerance)
