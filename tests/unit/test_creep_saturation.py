"""Creep saturation laws: the linear limit for small creep, mu N for large creep, monotone force.

SHE: F/(mu N) = e - e^2/3 + e^3/27 (e < 3), 1 beyond. Polach (k_A = k_S = 1): F/(mu N) =
(2/pi)(eps/(1+eps^2) + arctan eps), eps = pi e / 4: tends to F_lin for small e and to mu N
for large e (arctan -> pi/2). Both are checked against these limits and for a non-decreasing
force; the vectorised versions in toolbox/components/wheel_rail.py use the same formulas.
"""
from __future__ import annotations

import numpy as np
import pytest

from bridgetrain.nonlinear.profile_contact import polach_saturation, she_saturation


@pytest.mark.parametrize("law", [she_saturation, polach_saturation])
def test_limits_and_monotonicity(law):
    assert law(1e-6, 1.0) == pytest.approx(1.0, rel=1e-3)          # linear theory at small creep
    assert law(1e3, 1.0) * 1e3 == pytest.approx(1.0, rel=2e-3)      # saturated at mu N
    e = np.linspace(1e-3, 20, 400)
    force = np.array([law(x, 1.0) * x for x in e])
    assert np.all(np.diff(force) >= -1e-12) and force.max() <= 1.0 + 1e-12
    assert law(1.0, 0.0) == 0.0


def test_she_at_the_cut():
    assert she_saturation(3.0, 1.0) * 3.0 == pytest.approx(1.0)
    assert she_saturation(1.0, 1.0) == pytest.approx(1 - 1 / 3 + 1 / 27)
