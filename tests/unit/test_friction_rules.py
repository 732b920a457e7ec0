"""Friction limit rules (nonlinear/friction_rules.py): each rule against its formula, the
registry (a new rule is one decorated function), and a clear error for an unknown rule."""
from __future__ import annotations

import math

import pytest

from bridgetrain.errors import ParameterError
from bridgetrain.nonlinear import friction_rules as fr


def test_rules_match_their_formulas():
    n = 50e3
    mu, angle, share = 0.1, math.radians(40), 0.6
    t = math.tan(angle)
    p = {"mu": mu, "angle": angle, "share": share}
    assert fr.friction_limit("wedge", p, n, True) == pytest.approx(mu * share * n / (t - mu), rel=1e-12)
    assert fr.friction_limit("wedge", p, n, False) == pytest.approx(mu * share * n / (t + mu), rel=1e-12)
    assert fr.friction_limit("coulomb", {"mu": 0.3}, n) == pytest.approx(0.3 * n, rel=1e-12)
    assert fr.friction_limit("centre_plate", {"mu": 0.2, "radius": 0.15}, n) == pytest.approx(2 / 3 * 0.2 * n * 0.15)
    assert fr.friction_limit("plate_rocking", {"radius": 0.15}, n) == pytest.approx(n * 0.15)
    assert "wedge" in fr.USES_CLOSING and "coulomb" not in fr.USES_CLOSING


def test_a_registered_rule_is_used_and_an_unknown_one_named():
    @fr.friction_rule("test_double")
    def double(params, normal, closing):
        return 2 * params["mu"] * normal

    try:
        assert fr.friction_limit("test_double", {"mu": 0.5}, 10.0) == 10.0
    finally:
        del fr.FRICTION_RULES["test_double"]
    with pytest.raises(ParameterError, match="coulomb"):
        fr.friction_limit("nonsense", {}, 1.0)
