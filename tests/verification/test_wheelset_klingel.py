"""Kinematic (Klingel) oscillation of a free wheelset on the 1:20 cone at low speed.

Wavelength of the lateral oscillation vs lambda = 2 pi sqrt(r0 e0 / gamma) = 17.25 m
(r0 = 0.475 m, e0 = 0.79 m, gamma = 0.05). At 3 m/s inertia is negligible, so the wheelset
follows the kinematic path; the tolerance 3 % is the issue's (measured: see test output).
"""
from __future__ import annotations

import math

import numpy as np
import pytest

import bridgetrain as bt


def test_klingel_wavelength():
    speed = 3.0
    case = bt.Case.from_dict({"train": {"kind": "wheelset", "initial_lateral_shift": 0.003},
                              "motion": {"speed": speed, "start_position": -200.0},
                              "solver": {"end_time": 20.0, "time_step": 1e-3, "output_step": 0.005}})
    r = bt.run(case)
    assert r.ok, r.message
    y = r["train/bodies/displacement"][:, 0, 1]
    x = r["train/position"]
    crossings = x[1:][np.diff(np.sign(y)) != 0]
    assert crossings.size >= 5
    wavelength = 2 * np.diff(crossings).mean()
    ref = 2 * math.pi * math.sqrt(0.475 * 0.79 / 0.05)
    assert wavelength == pytest.approx(ref, rel=0.03)
    assert np.abs(y).max() < 0.01  # guided: the oscillation stays bounded
