"""Sticking stiffnesses from contact mechanics (nonlinear/contact_compliance.py, issue 25).

References: Mindlin's tangential compliance of a stuck circular contact between two equal steel
bodies, delta = Q (2 - nu) / (4 G a) (Johnson 1985, eq. 7.41 with both bodies alike), and the
Reissner-Sagoci torsion of a bonded circular punch, T = (16/3) G a^3 beta on one half-space
(two equal bodies in series: half that), evaluated here by hand from the formulas; tolerance
1e-12 (the same arithmetic). Then the wagon files' sticking stiffnesses are the formulas at
the stated geometry (their comments), within 0.5 % (the files carry three digits).
"""
from __future__ import annotations

import math

import pytest

from bridgetrain.models import presets
from bridgetrain.nonlinear import contact_compliance as cc
from bridgetrain.nonlinear.side_bearer_friction import DEFAULT_STICKING_STIFFNESS

G, NU = cc.G_STEEL, cc.NU_STEEL


def test_mindlin_and_reissner_sagoci_for_equal_steel_bodies():
    a = 0.1
    area = math.pi * a ** 2
    assert cc.tangential_contact_stiffness(area) == pytest.approx(4.0 * G * a / (2.0 - NU), rel=1e-12)
    assert cc.torsional_contact_stiffness(a) == pytest.approx(0.5 * 16.0 / 3.0 * G * a ** 3, rel=1e-12)
    assert cc.in_series(2.0, 2.0) == pytest.approx(1.0)
    assert cc.shear_stiffness(0.01, 0.5) == pytest.approx(G * 0.02)


@pytest.mark.parametrize("wagon", ["12-132-loaded", "12-132-empty"])
def test_wagon_files_sticking_stiffnesses_are_the_stated_physics(wagon):
    nl = presets.wagon_preset(wagon)["nonlinear"]
    face = cc.tangential_contact_stiffness(0.03)
    wedge_set = 2.0 * cc.in_series(face, face, cc.shear_stiffness(0.0045, 0.3))
    radius = presets.wagon_preset(wagon)["bogie"]["centre_plate_radius"]
    expected = {"wedge_sticking_stiffness": wedge_set,
                "centre_plate_sticking_stiffness": cc.torsional_contact_stiffness(radius),
                "axle_box_sticking_stiffness": cc.in_series(cc.tangential_contact_stiffness(0.015), 1e9),
                "side_bearer_sticking_stiffness": cc.in_series(cc.tangential_contact_stiffness(0.01),
                                                               cc.shear_stiffness(0.002, 0.2))}
    for key, value in expected.items():
        assert nl[key] == pytest.approx(value, rel=5e-3), key
    assert DEFAULT_STICKING_STIFFNESS == pytest.approx(expected["side_bearer_sticking_stiffness"], rel=5e-3)
