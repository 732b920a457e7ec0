"""Force-driven braking (motion.driving = "forces", models/brakes.py, toolbox/longitudinal.py).

(a) Rigid ground, uniform braking: brakes applied at once on every axle (filling time 0, wave
    speed 1e5 m/s) with a constant shoe friction: the train decelerates at a = sum B / M, so its
    stopping distance is v0^2 / (2 a). Within 1 % (the issue's); measured -0.02 % (the
    sticking regularisation B tanh(v / 0.05 m/s) near standstill and the coupler oscillation).
(b) On the span, quasi-static braking (3 m/s, cylinders filling over 2 s, the wagon on the span):
    the sum of the longitudinal bearing forces on the span equals minus the brake force of the
    axles on the span, averaged over the fully applied phase: within 2 % (the issue's); the
    span's longitudinal inertia and the coupler/suspension oscillations average out. With every
    friction element on (free-end sliding bearings mu = 0.03 sticking: measured +0.4 %, the
    fixed bearing takes about half) and off (the fixed bearing takes it all).
"""
from __future__ import annotations

import numpy as np
import pytest

import bridgetrain as bt
from bridgetrain.models.trains import G_STANDARD


def test_stopping_distance_on_rigid_ground():
    v0, phi = 40 / 3.6, 0.3
    case = bt.Case.from_dict({
        "train": {"kind": "freight", "wagons": 2},
        "motion": {"speed": v0, "start_position": -400.0, "driving": "forces"},
        "braking": {"enabled": True, "start_position": -400.0, "shoe": "constant", "shoe_friction": phi,
                    "filling_time": 0.0, "wave_speed": 1e5}})
    r = bt.run(case)
    assert r.ok, r.message
    mass = sum(case.axle_loads) / G_STANDARD
    shoe = 83356.5   # N per axle, the wagon's [brakes] table
    a = 8 * phi * shoe / mass
    x = r["train/position"]
    assert r["train/speed"][-1] == pytest.approx(0.0, abs=0.02)
    assert x[-1] - x[0] == pytest.approx(v0 ** 2 / (2 * a), rel=0.01)
    assert x[-1] < 0.0        # stopped before the span


@pytest.mark.parametrize("friction", [True, False])
def test_bearing_reaction_equals_brake_force_on_the_span(friction):
    case = bt.Case.from_dict({
        "nonlinear": {"friction": friction},
        "train": {"kind": "freight", "wagons": 1},
        "motion": {"speed": 3.0, "start_position": 19.0, "driving": "forces"},
        "braking": {"enabled": True, "start_position": 19.0, "shoe": "constant", "shoe_friction": 0.3,
                    "filling_time": 2.0},
        "solver": {"end_time": 3.6}})
    r = bt.run(case)
    assert r.ok, r.message
    t, v = r.time, r["train/speed"]
    reaction = r["bridge/supports/longitudinal_force"]
    brake = r["train/brakes/force"].sum(axis=1)
    full = (t > 2.2) & (v > 0.3)
    assert full.sum() > 100
    assert reaction[full].mean() == pytest.approx(-brake[full].mean(), rel=0.02)
    if friction:   # the sliding bearings stick below mu N and carry part of it
        assert np.abs(r["bridge/supports/friction_force"][full].sum(axis=1)).mean() > 0.2 * brake[full].mean()


def test_constant_traction_accelerates_the_train_as_one_mass():
    """(c) Constant tractive force F at the head on rigid ground: the train (couplers, suspension)
    gains v0 + F t / M over t; within 1 % of the speed gain (coupler oscillations average out
    over the mean wheelset speed); measured -0.006 %."""
    v0, force, t_end = 10.0, 300e3, 4.0
    case = bt.Case.from_dict({
        "train": {"kind": "freight", "wagons": 2},
        "motion": {"speed": v0, "start_position": -400.0, "driving": "forces"},
        "traction": {"force": force}, "solver": {"end_time": t_end}})
    r = bt.run(case)
    assert r.ok, r.message
    mass = sum(case.axle_loads) / G_STANDARD
    t, v = r.time, r["train/speed"]
    late = t > t_end - 0.5
    expected = v0 + force * t[late] / mass
    assert np.mean(v[late] - v0) == pytest.approx(np.mean(expected - v0), rel=0.01)
    assert r["train/traction/force"][-1] == pytest.approx(force)


@pytest.mark.parametrize("friction", [False, True])
def test_prescribed_braking_reaches_the_span_through_the_wheels(friction):
    """(d) motion.driving = "prescribed" with a deceleration (components/drive.PrescribedDrive):
    two wagons on the span brake from 3 m/s at 1.5 m/s2 to a stop. Momentum balance of train and
    span along x: the impulse of the longitudinal bearing forces over the run equals the train's
    momentum change, sum m_i (v_i(T) - v0) (M a t_stop plus what the bodies still move on their
    suspension at T), within 2 % (the issue's); the span's own momentum at T and the one-step lag
    of the loads are far below that. With the friction elements on too (sliding bearings
    sticking, the wedges). Without this the force went to ground through the driving
    constraints (the 1.1 kN of 187 kN the issue measured)."""
    from bridgetrain.models.train_builder import vehicle_spec
    v0, a = 3.0, -1.5
    case = bt.Case.from_dict({
        "nonlinear": {"friction": friction}, "train": {"kind": "freight", "wagons": 2},
        "motion": {"speed": v0, "acceleration": a, "start_position": 28.0}, "solver": {"end_time": 3.0}})
    r = bt.run(case)
    assert r.ok, r.message
    t = r.time
    spec, _ = vehicle_spec(case.config)
    m = np.array([b.mass for b in spec.bodies])
    v_end = r["train/bodies/velocity"][-1, :, 0]
    momentum_change = float(m @ (v_end - v0))
    assert np.all(r["train/bodies/velocity"][-1, :, 0] < 0.3 * v0)   # stopped; the bodies sway on the bogies
    lon = r["bridge/supports/longitudinal_force"]
    impulse = float(np.sum(0.5 * (lon[1:] + lon[:-1]) * np.diff(t)))
    print(f"impulse {impulse:.1f} N s, momentum change {momentum_change:.1f} N s")
    assert impulse == pytest.approx(momentum_change, rel=0.02)
    drive = r["train/axles/drive_force"]
    assert drive.shape[1] == 8
    braking = (t > 0.2) & (t < 1.8)
    share = drive[braking].mean(axis=0) / (m.sum() * a)     # each axle: about its 1/8 share of M a
    if friction:
        # the stuck axle-box crowns (physical sticking stiffness, issue 25) make each bogie one
        # frame: its two axles share its quarter unevenly (measured 0.104-0.143), the bogie pair not
        assert share.reshape(-1, 2).sum(axis=1) == pytest.approx(np.full(4, 1 / 4), abs=0.015)
    else:
        assert share == pytest.approx(np.full(8, 1 / 8), abs=0.02)
