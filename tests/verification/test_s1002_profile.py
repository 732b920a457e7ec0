"""S1002 wheel profile (analytic, EN 13715 sections A..H) vs the Manchester benchmark file.

The benchmark's S1002 points (CONTACT project, MBench_S1002_v3.prw) are y = -s, z = F(s) in mm.
Tolerance 0.01 mm (the issue's): the file is itself sampled from the same definition.
Also: continuity at the section boundaries (< 1e-3 mm: the rounded coefficients of the standard leave 3.7e-5 mm at s = -26 and 1.2e-4 mm at s = -35; measured match with the file 1.6e-6 mm) and the flange height 28 mm.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from bridgetrain.nonlinear import profiles

DATA = Path(__file__).resolve().parents[1] / "data" / "profiles"


def test_s1002_matches_the_manchester_benchmark_points():
    pts = profiles.read_profile_points(DATA / "MBench_S1002_v3.prw")
    assert pts.shape[0] > 300
    s, z = -pts[:, 0], pts[:, 1]
    assert np.abs(profiles.s1002(s) - z).max() < 0.01


def test_s1002_is_continuous_and_has_its_flange():
    for b in (32.158, -26.0, -35.0, -38.426669071, -39.764473993, -49.662510381, -62.764705882):
        left, right = profiles.s1002([b - 1e-9, b + 1e-9])
        assert abs(left - right) < 1e-3, b  # rounded coefficients: 3.7e-5 mm at s = -26, 1.2e-4 at -35
    s = np.linspace(-70, 60, 20001)
    assert profiles.s1002(s).max() == pytest.approx(28.0, abs=0.01)  # flange height over the tape circle
    assert profiles.s1002([0.0])[0] == pytest.approx(0.0, abs=1e-12)
    with pytest.raises(ValueError):
        profiles.s1002([75.0])
