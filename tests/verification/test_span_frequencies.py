"""Natural frequencies of the rigid-segment span vs Euler-Bernoulli / rod closed forms.

Simply supported span (bearings of models/supports.py, torsion restrained at both ends, axial
fixed at one end): vertical and lateral bending f_j = j^2 pi/(2 L^2) sqrt(EI/mu), torsion
f_j = j/(2L) sqrt(GJ/i_t), axial (fixed-free) f_1 = 1/(4L) sqrt(EA/mu).

Tolerances: at the default N = 21 the measured errors are 5e-5 (f1), 2e-4 (f2), 5e-4 (f3),
1e-3 and 4e-3 (torsion 1, 2), 3e-4 (axial); the bending floor of 5e-5 j^2 is the shear flexibility of the
"rigid" shear links (kGA = 1e4 pi^2 EI/L^2, span.py). Asserting 1e-3 for bending, 6e-3 for torsion and 3e-3 for
axial leaves margin; the issue's requirement (f1 within 1 %) is met 200-fold.
Convergence: torsion and axial errors fall as 1/N^2 (ratio ~4 per halving of d).
"""
from __future__ import annotations

import math

import pytest

import bridgetrain as bt
from bridgetrain.modes import compute_modes

from .closed_form import eb_frequency


def _modes_by_family(N, preset="benchmark-vbi-25", **bridge):
    case = bt.Case.from_dict({"bridge": {"preset": preset, "segments": N, **bridge}})
    fam = {}
    for m in compute_modes(case, 16):
        fam.setdefault(m["family"], []).append(m["frequency"])
    return case.span, fam


def _closed_forms(p):
    L, mu = p.length, p.mass_per_length
    return {
        "vertical bending": [eb_frequency(j, L, p.EI_vertical, mu) for j in (1, 2, 3)],
        "lateral bending": [eb_frequency(1, L, p.EI_lateral, mu)],
        "torsion": [j / (2 * L) * math.sqrt(p.GJ / p.torsional_inertia) for j in (1, 2)],
        "axial": [1 / (4 * L) * math.sqrt(p.EA / mu)],
    }


def test_default_discretisation_matches_closed_forms():
    p, fam = _modes_by_family(21)
    ref = _closed_forms(p)
    tol = {"vertical bending": 1e-3, "lateral bending": 1e-3, "torsion": 6e-3, "axial": 3e-3}
    for family, values in ref.items():
        for j, f_ref in enumerate(values):
            assert fam[family][j] == pytest.approx(f_ref, rel=tol[family]), (family, j + 1)


def test_default_span_preset_f1_within_one_percent():
    # bearings on the axis, as the closed form has them
    p, fam = _modes_by_family(21, "steel-composite-33.6", bearing_height=0.0)
    assert fam["vertical bending"][0] == pytest.approx(p.euler_bernoulli_vertical(1), rel=0.01)


def test_bearings_below_the_axis_mobilise_the_girders_longitudinal_mass():
    """Bearings 1.8 m below the axis (the default span's bearing plane), the fixed one rigid along x: the end rotation
    theta drags the whole girder along x by h theta, adding the rotary inertia M h^2 at that
    end; by Rayleigh's quotient with the first mode (theta = pi w0 / L) f1 drops by the factor
    1 / sqrt(1 + 2 (pi h / L)^2) (M = mu L, modal mass mu L / 2), -2.7 % for h = 1.8 m,
    L = 33.6 m; within 0.5 % of that factor (the rest: the axial flexibility of the girder)."""
    p, fam = _modes_by_family(21, "steel-composite-33.6", bearing_height=1.8, pier_stiffness=0.0)
    h = p.bearing_height
    expected = p.euler_bernoulli_vertical(1) / math.sqrt(1 + 2 * (math.pi * h / p.length) ** 2)
    assert fam["vertical bending"][0] == pytest.approx(expected, rel=5e-3)


@pytest.mark.parametrize("family,index", [("torsion", 0), ("axial", 0), ("vertical bending", 2)])
def test_convergence_with_segments(family, index):
    errors = []
    for N in (6, 11, 21):
        p, fam = _modes_by_family(N)
        ref = _closed_forms(p)[family][index]
        errors.append(abs(fam[family][index] / ref - 1))
    assert errors[0] > errors[1] > errors[2]
    if family != "vertical bending":  # bending f3 reaches the shear floor early
        assert errors[0] / errors[1] > 3.0 and errors[1] / errors[2] > 3.0  # ~ (d ratio)^2 = 4


def test_mode_labels_are_in_frequency_order():
    _, fam = _modes_by_family(21)
    for values in fam.values():
        assert values == sorted(values)
