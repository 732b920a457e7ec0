"""A constant force crossing a simply supported beam vs Fryba's closed-form series solution.

Beam: L = 25 m, mu = 18 358 kg/m, EI such that f1 = 2 Hz, undamped; force P = 100 kN at speed
parameters alpha = v/(2 f1 L) = 0.1, 0.25, 0.5, 1.0. Compared: the largest midspan deflection
(during the crossing and one period of free vibration after it) over PL^3/(48 EI), against the
series of closed_form.fryba_midspan_deflection (50 modes).

Tolerance 2 % (the issue's); measured errors are 0.09-0.13 % (h = 1e-3 s, N = 21): the
discretisation floor of the chain (static -0.24 % under a point load, less for a moving one)
plus the time step. The tighter 0.5 % bound is asserted too, so a regression shows early.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

import bridgetrain as bt

from .closed_form import fryba_midspan_deflection

L, MU, F1, P = 25.0, 18358.0, 2.0, 100e3
EI = (2 * F1 * L * L / math.pi) ** 2 * MU


@pytest.mark.parametrize("alpha", [0.1, 0.25, 0.5, 1.0])
def test_moving_force_daf_matches_fryba(alpha):
    speed = alpha * 2 * F1 * L
    case = bt.Case.from_dict({
        "bridge": {"preset": "benchmark-vbi-25", "EI_vertical": EI, "damping_ratio": 0.0},
        "train": {"kind": "moving-forces", "axle_positions": [0.0], "axle_loads": [P]},
        "motion": {"speed": speed},
        "solver": {"time_step": 1e-3, "after_time": 1.0 / F1},
    })
    result = bt.run(case)
    assert result.ok, result.message
    static = P * L ** 3 / (48 * EI)
    ref = fryba_midspan_deflection(result.time, P, speed, L, EI, MU).max()
    got = result.summary["max_deflection"]
    assert got / static == pytest.approx(ref / static, rel=0.02)
    assert got == pytest.approx(ref, rel=0.005)
    # the deflection history follows the series too, not only its peak
    z = -result["bridge/midspan/displacement"][:, 2]
    assert np.abs(z - fryba_midspan_deflection(result.time, P, speed, L, EI, MU)).max() < 0.01 * ref
