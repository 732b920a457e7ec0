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


def test_array_rules_equal_their_scalar_evaluation():
    """Rules registered with arrays=True give, element-wise on arrays, exactly the scalar values."""
    import numpy as np
    normal = np.array([0.0, 12e3, 50e3, 81e3])
    closing = np.array([True, False, True, False])
    params = {"wedge": {"mu": np.array([0.1, 0.2, 0.1, 0.3]), "angle": np.radians([40, 45, 37, 40]),
                        "share": np.array([0.6, 0.5, 0.6, 0.4])},
              "coulomb": {"mu": np.array([0.3, 0.2, 0.1, 0.25])},
              "centre_plate": {"mu": np.array([0.2, 0.2, 0.3, 0.1]), "radius": np.array([0.15, 0.2, 0.15, 0.1])},
              "plate_rocking": {"radius": np.array([0.15, 0.2, 0.15, 0.1])},
              "side_bearer": {"mu": np.array([0.25, 0.2, 0.3, 0.1])}}
    import bridgetrain.nonlinear.side_bearer_friction  # noqa: F401  (registers its rule)
    for name, p in params.items():
        assert name in fr.TAKES_ARRAYS
        together = fr.rule_of(name)(p, normal, closing)
        one_by_one = [fr.friction_limit(name, {k: v[j] for k, v in p.items()}, float(normal[j]), bool(closing[j]))
                      for j in range(normal.size)]
        assert np.array_equal(together, one_by_one), name


def test_update_limits_calls_a_scalar_rule_per_element_and_an_array_rule_once():
    """FrictionElements.update_limits: a rule without arrays=True per element with floats, a
    rule with it once for all its elements; limits written only where they changed by more than
    LIMIT_CHANGE (0.5 %)."""
    from types import SimpleNamespace

    import numpy as np

    from bridgetrain.components.elements import FrictionElement, FrictionElements

    calls = []

    @fr.friction_rule("test_scalar")
    def scalar(params, normal, closing):
        assert isinstance(normal, float) and isinstance(closing, bool)
        calls.append(normal)
        return params["mu"] * normal

    try:
        fe = FrictionElements.__new__(FrictionElements)
        specs = [SimpleNamespace(rule="test_scalar", params={"mu": 0.1 * (k + 1)}) for k in range(3)] + \
                [SimpleNamespace(rule="coulomb", params={"mu": 0.3}) for _ in range(2)]
        fe.elements = [FrictionElement(sp, SimpleNamespace(connector=k), k % 2, fr.rule_of(sp.rule), False)
                       for k, sp in enumerate(specs)]
        fe.sources, fe.limits, fe.limit_log, fe._read_plan = [None, None], np.full(5, np.nan), [], {}
        fe.groups = fe.rule_groups()
        normals = [1000.0, 2000.0]
        fe.read = lambda system, which, signed=False: list(normals)
        written = {}
        system = SimpleNamespace(time=lambda: 0.5,
                                 set_friction_limit=lambda el, limit: written.__setitem__(el.connector, limit))
        fe.update_limits(system)
        assert len(calls) == 3
        assert written == pytest.approx({0: 100.0, 1: 400.0, 2: 300.0, 3: 600.0, 4: 300.0})
        written.clear()
        normals[:] = [1003.0, 2100.0]        # +0.3 % (kept) and +5 % (rewritten)
        fe.update_limits(system)
        assert written == pytest.approx({1: 420.0, 3: 630.0})
        assert len(fe.limit_log) == 7
    finally:
        del fr.FRICTION_RULES["test_scalar"]
