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


def test_compute_limits_calls_a_scalar_rule_per_element_and_an_array_rule_once():
    """FrictionElements.compute_limits: a rule without arrays=True per element with floats, a
    rule with it once for all its elements, each at its own source's normal force."""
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
        fe.sources, fe._read_plan = [None, None], {}
        fe.groups = fe.rule_groups()
        fe.read = lambda system, which, signed=False: np.array([1000.0, 2000.0])   # read returns an array
        limits = fe.compute_limits(None)
        assert len(calls) == 3
        assert limits == pytest.approx([100.0, 400.0, 300.0, 600.0, 300.0])
    finally:
        del fr.FRICTION_RULES["test_scalar"]


def test_step_limits_predict_correct_and_log():
    """StepLimits: the first accepted limits at the start; a pre-step accepts the last step's
    limits and writes their linear extrapolation; a post-Newton writes the solved state's limits
    and returns the largest change of a sliding element only; limits_at holds each accepted
    value from its step's end."""
    from types import SimpleNamespace

    import numpy as np

    from bridgetrain.components.friction_limits import StepLimits

    # system.time() is the end of the step being solved in its post-Newton calls, and the start
    # of the next step in its pre-step call: the same value
    state = {"t": 0.0, "normal": np.array([100.0, 200.0]), "sliding": np.array([True, False])}
    written = {}
    system = SimpleNamespace(time=lambda: state["t"], friction_sliding=lambda els: state["sliding"],
                             set_friction_limits=lambda els, limits: written.update(zip(els, limits)))
    lim = StepLimits(["a", "b"], lambda s: 0.5 * state["normal"])
    lim.predict(system)                        # before the statics: the current state's limits
    assert written == {"a": 50.0, "b": 100.0}
    lim.start(system)
    state["t"], state["normal"] = 0.001, np.array([110.0, 220.0])
    assert lim.correct(system) == pytest.approx(5.0)          # sliding a changed by 5 N; b sticks
    lim.predict(system)                        # t = 1 ms accepted (55, 110): extrapolated from (50, 100)
    assert written["a"] == pytest.approx(60.0) and written["b"] == pytest.approx(120.0)
    state["t"] = 0.002
    assert lim.correct(system) == pytest.approx(5.0)          # the solved state's limit is 55 again
    state["normal"] = np.array([130.0, 260.0])
    assert lim.correct(system) == pytest.approx(10.0)         # a second solve of the step: 65
    lim.predict(system)                        # next pre-step: accepted (65, 130) at 2 ms; 2 x 65 - 55 = 75
    assert written["a"] == pytest.approx(75.0) and written["b"] == pytest.approx(150.0)
    state["t"] = 0.003
    written.clear()
    state["normal"] = np.array([150.0 + 1e-3, 300.0])        # a: 75.0005, within WRITE_TOLERANCE of 75
    assert lim.correct(system) == pytest.approx(5e-4)         # the change is reported, not written
    assert written == {}
    held = lim.limits_at(np.array([0.0, 0.0015, 0.002, 0.0025]))
    assert held[:, 0] == pytest.approx([50.0, 55.0, 65.0, 65.0])
