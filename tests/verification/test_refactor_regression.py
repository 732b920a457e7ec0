"""Results unchanged by refactoring: the run summaries of the reference cases
(tests/regression_cases.py: every model path) equal the stored "before" values.

Tolerance 1e-9 relative (architecture issue): the same items in the same order with the same
parameters give the same floating-point operations, so any difference beyond round-off in the
last digits means the physics changed. Absolute floor 1e-15 for values that are 0.
"""
from __future__ import annotations

import json
import math

import pytest

from tests.regression_cases import CASES, STORE, summaries

BEFORE = json.loads(STORE.read_text())


def _value(v):
    return float(v) if isinstance(v, str) else v


@pytest.mark.slow
@pytest.mark.parametrize("name", list(CASES))
def test_summary_equals_before(name):
    after = summaries([name])[name]
    before = {k: _value(v) for k, v in BEFORE[name].items()}
    assert set(before) <= set(after), f"metrics lost: {set(before) - set(after)}"
    for key, b in before.items():
        a = after[key]
        if math.isnan(b):
            assert math.isnan(a), (key, a)
        else:
            assert a == pytest.approx(b, rel=1e-9, abs=1e-15), (key, a, b)
