"""Static deflection of the segment chain vs Euler-Bernoulli.

Central point load: PL^3/(48 EI). The rigid-segment chain concentrates the curvature in the
links, which is the midpoint rule for the unit-load integral; under a concentrated load this
underestimates the deflection by about 1/(N-1)^2 (measured: -6.2 % at N = 5, -0.99 % at 11,
-0.24 % at 21, -0.05 % at 41). The tolerance 1.5/(N-1)^2 follows that error law; the order of
convergence is checked separately (error ratio ~4 per halving of d).
Influence line (load at x, deflection at midspan): P x (3L^2 - 4x^2)/(48 EI) for x <= L/2.
"""
from __future__ import annotations

import numpy as np
import pytest

import bridgetrain as bt

from ..conftest import static_midspan_deflection

P = 100e3


def _case(N):
    return bt.Case.from_dict({"bridge": {"preset": "benchmark-vbi-25", "segments": N}})


@pytest.mark.parametrize("N", [11, 21, 41])
def test_central_point_load(N):
    case = _case(N)
    p = case.span
    ref = P * p.length ** 3 / (48 * p.EI_vertical)
    d = static_midspan_deflection(case, [p.length / 2], P)[0]
    assert d == pytest.approx(ref, rel=1.5 / (N - 1) ** 2)


def test_second_order_convergence():
    errs = []
    for N in (11, 21, 41):  # odd N: the load sits on a reference point (even N: on a link)
        case = _case(N)
        p = case.span
        ref = P * p.length ** 3 / (48 * p.EI_vertical)
        errs.append(abs(static_midspan_deflection(case, [p.length / 2], P)[0] / ref - 1))
    assert 3.0 < errs[0] / errs[1] < 5.5 and 3.0 < errs[1] / errs[2] < 5.5


def test_influence_line_and_continuity_across_links():
    """Midspan deflection as a load crosses the span: close to the Euler-Bernoulli influence line
    everywhere, and continuous where the load switches from one segment to the next."""
    case = _case(21)
    p = case.span
    L = p.length
    d = L / 20
    x = np.linspace(0.0, L / 2, 41)
    got = static_midspan_deflection(case, x, P)
    ref = P * x * (3 * L ** 2 - 4 * x ** 2) / (48 * p.EI_vertical)
    assert np.abs(got - ref).max() < 0.01 * ref.max()
    cuts = d * (np.arange(3, 10) + 0.5)
    eps = 1e-6
    left = static_midspan_deflection(case, cuts - eps, P)
    right = static_midspan_deflection(case, cuts + eps, P)
    # the jump across a link is the shear slip of that link only: far below the discretisation error
    assert np.abs(left - right).max() < 1e-4 * ref.max()
