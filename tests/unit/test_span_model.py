"""Segment geometry, mass/inertia bookkeeping, link stiffness and Rayleigh coefficients."""
from __future__ import annotations

import math

import numpy as np
import pytest

from bridgetrain.errors import ParameterError
from bridgetrain.models.damping import modal_damping_ratio, rayleigh_coefficients
from bridgetrain.models.span import SpanParameters, link_stiffness, span_geometry

P = SpanParameters(length=30.0, segments=16, mass_per_length=5e3, torsional_inertia=2e3,
                   EI_vertical=3e10, EI_lateral=9e10, GJ=1e10, EA=5e10)


def test_geometry_conserves_mass_and_inertia():
    g = span_geometry(P)
    assert g.lengths.sum() == pytest.approx(30.0)
    assert g.masses.sum() == pytest.approx(5e3 * 30.0)
    assert g.x_ref[0] == 0.0 and g.x_ref[-1] == pytest.approx(30.0)
    # torsional inertia of all pieces = i_t L; pitch inertia about the span centre = mu L^3 / 12
    assert g.inertias[:, 0, 0].sum() == pytest.approx(2e3 * 30.0)
    com_x = g.x_ref + g.com_offsets
    j_centre = sum(g.inertias[i, 1, 1] - g.masses[i] * g.com_offsets[i] ** 2 + g.masses[i] * (com_x[i] - 15.0) ** 2
                   for i in range(16))
    assert j_centre == pytest.approx(5e3 * 30.0 ** 3 / 12, rel=1e-12)


def test_link_stiffness_is_the_beam_over_the_link_length():
    d = 2.0
    K = link_stiffness(P, d)
    assert np.allclose(K, K.T) and np.all(np.linalg.eigvalsh(K) > 0)
    np.testing.assert_allclose(np.diag(K)[[0, 3, 4, 5]], np.array([5e10, 1e10, 3e10, 9e10]) / d)
    assert K[2, 2] == pytest.approx(1e4 * math.pi ** 2 * 3e10 / 30.0 ** 2 / d)
    K2 = link_stiffness(SpanParameters(**{**P.__dict__, "GA_shear": 4e9}), d)
    assert K2[1, 1] == K2[2, 2] == pytest.approx(4e9 / d)


def test_rayleigh_gives_target_damping_at_both_anchors():
    a, b = rayleigh_coefficients(0.02, 3.0, 30.0)
    assert modal_damping_ratio(3.0, a, b) == pytest.approx(0.02)
    assert modal_damping_ratio(30.0, a, b) == pytest.approx(0.02)
    assert modal_damping_ratio(10.0, a, b) < 0.02 < modal_damping_ratio(60.0, a, b)


def test_parameters_reject_non_physical_values():
    with pytest.raises(ParameterError, match="bridge.segments"):
        SpanParameters(**{**P.__dict__, "segments": 1})
    with pytest.raises(ParameterError, match="bridge.GJ"):
        SpanParameters(**{**P.__dict__, "GJ": 0.0})
