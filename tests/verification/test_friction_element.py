"""Dry friction element: Coulomb free decay of a spring-mass, and stick until mu N then slip.

Coulomb decay (Den Hartog): mass m on a spring k with friction force F: each half period
pi sqrt(m/k) the amplitude drops by 2F/k (4F/k per period), the period is unchanged, and the
mass stops where |x| <= F/k (dead band). Tolerances: decrement 2 % of 2F/k and period 0.5 %
(bristle stiffness 1e3 k makes the sticking compliance 0.1 % of the spring's); final position
inside the dead band.
Stick-slip: a force ramp F(t) on a block held by friction F_max: displacement stays below
F_max / k_stick until F reaches F_max (within 1 %), then the block slides.
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.signal import find_peaks

from bridgetrain.nonlinear.friction import FrictionSpec, add_friction, centre_plate_torque, wedge_friction_force

from .one_dof import OneDof

M, K, F = 10.0, 1000.0, 5.0


def test_coulomb_free_decay():
    sys = OneDof(M, x0=0.1)
    add_friction(sys.mbs, sys.ground, sys.body, [0, 0, 0], [0, 0, 0], [1, 0, 0],
                 FrictionSpec(F, sticking_stiffness=1e6, sticking_damping=1e3, spring=K))
    sys.watch()
    t, x, v = sys.run(6.0, 1e-4)
    peaks, _ = find_peaks(np.abs(x), height=2 * F / K)
    amps = np.abs(x[peaks])
    assert amps.size >= 4
    np.testing.assert_allclose(-np.diff(amps), 2 * F / K, rtol=0.02)
    half = np.diff(t[peaks]).mean()
    assert half == pytest.approx(math.pi * math.sqrt(M / K), rel=0.005)
    assert abs(x[-1]) <= F / K * 1.001 and abs(v[-1]) < 1e-3


def test_stick_until_the_limit_then_slip():
    limit, k_stick, rate = 100.0, 1e7, 100.0  # N, N/m, N/s
    sys = OneDof(M)
    add_friction(sys.mbs, sys.ground, sys.body, [0, 0, 0], [0, 0, 0], [1, 0, 0],
                 FrictionSpec(limit, sticking_stiffness=k_stick, sticking_damping=1e4))
    sys.watch()

    def ramp(mbs, t):
        mbs.SetLoadParameter(sys.load, "loadVector", [rate * t, 0, 0])
        return True

    t, x, v = sys.run(1.5, 1e-4, ramp)
    force = rate * t
    stuck = force < 0.99 * limit
    assert np.abs(x[stuck]).max() <= limit / k_stick * 1.01
    slip_start = t[np.argmax(np.abs(v) > 1e-4)]
    assert rate * slip_start == pytest.approx(limit, rel=0.01)
    assert x[-1] > 10 * limit / k_stick  # sliding once past the limit


def test_closed_forms_used_by_the_elements():
    assert centre_plate_torque(0.2, 300e3, 0.15) == pytest.approx(2 / 3 * 0.2 * 300e3 * 0.15)
    a = math.radians(45)
    assert wedge_friction_force(0.3, 10e3, a, True) == pytest.approx(0.3 * 10e3 / (1 - 0.3))
    assert wedge_friction_force(0.3, 10e3, a, False) == pytest.approx(0.3 * 10e3 / (1 + 0.3))
