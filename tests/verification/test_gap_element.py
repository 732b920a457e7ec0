"""Gap element: a mass bouncing between two stops, and static equilibrium across a gap.

Bouncing: mass m at speed v0 between stops at +-g (stiffness k, undamped). Closed form: each
impact lasts half a period of the stop, pi sqrt(m/k), the free flight 2g/v0, so the period is
T = 2 (2g/v0 + pi sqrt(m/k)); the largest penetration is v0 sqrt(m/k); energy is conserved.
Tolerances: period 0.5 % (h = 1e-5 s resolves the 1 ms impact in 100 steps; measured below);
energy 0.5 % after ten impacts (undamped generalized alpha, rho = 1).
Static shift: a spring k1 pulled by F with a stop after the clearance g: u = F/k1 while
F < k1 g, else u = g + (F - k1 g)/(k1 + k_stop).
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from bridgetrain.nonlinear.gap import GapSpec, add_gap

from .one_dof import OneDof

M, V0, G, K = 10.0, 1.0, 0.01, 1e6


def test_mass_bouncing_between_two_stops():
    sys = OneDof(M, v0=V0)
    add_gap(sys.system, sys.ground, sys.body, [0, 0, 0], [0, 0, 0], [1, 0, 0], GapSpec(-G, G, K))
    sys.watch()
    t, x, v = sys.run(0.35, 1e-5)
    period_ref = 2 * (2 * G / V0 + math.pi * math.sqrt(M / K))
    # times at which the mass leaves the upper stop going back (x crosses +G downward)
    down = t[1:][(x[:-1] > G) & (x[1:] <= G)]
    assert down.size >= 4
    assert np.diff(down).mean() == pytest.approx(period_ref, rel=0.005)
    assert x.max() == pytest.approx(G + V0 * math.sqrt(M / K), rel=0.005)
    free = np.abs(x) < G * 0.9
    assert np.abs(np.abs(v[free]) - V0).max() < 0.005 * V0  # kinetic energy after each impact


@pytest.mark.parametrize("F", [50.0, 150.0, 400.0])
def test_static_equilibrium_across_a_gap(F):
    k1, stop = 1e4, 1e6
    spec = GapSpec(-1.0, G, stop, stop_damping=2e3, spring=k1)
    sys = OneDof(M)
    add_gap(sys.system, sys.ground, sys.body, [0, 0, 0], [0, 0, 0], [1, 0, 0], spec)
    sys.mbs.SetLoadParameter(sys.load, "loadVector", [F, 0, 0])
    sys.watch()
    t, x, v = sys.run(3.0, 1e-3)  # damped by the stop or settled slowly on the spring
    ref = F / k1 if F < k1 * G else G + (F - k1 * G) / (k1 + stop)
    settled = x[t > 2.0]
    assert abs(spec.force(ref) + F) < 1e-6 * F          # the reference law balances F at ref
    if F < k1 * G:   # undamped spring inside the clearance: oscillates about ref
        assert 0.5 * (settled.max() + settled.min()) == pytest.approx(ref, rel=0.01)
    else:
        assert settled.mean() == pytest.approx(ref, rel=0.01)
