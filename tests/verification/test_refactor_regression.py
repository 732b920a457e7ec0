"""Results unchanged by refactoring: the run summaries of the reference cases
(tests/regression_cases.py: every model path) equal the stored "before" values.

Tolerance 1e-9 relative (architecture issue): the same items in the same order with the same
parameters give the same floating-point operations, so any difference beyond round-off in the
last digits means the physics changed. Absolute floors by unit, far below any physical value,
for metrics that are round-off on a smooth track (Y/Q ~ 1e-13): 1e-9 for ratios, 1e-3 N, 1e-15 m,
1e-12 m s-2.

History: stored before the component refactor (summaries equal to 1e-9 after it, commit
335accc); regenerated once, deliberately, when the default gravity became standard gravity
(9.81 -> 9.80665 m s-2: multibody deck peaks -3.4e-4, as 9.80665/9.81 - 1) and the influence
line a single factorisation (static deflections +3e-9). The case "modal-freight-2" (vehicles on
the modal span) was added later with ``python -m tests.regression_cases --add``, the stored ones
left as they were. Regenerated again, deliberately, for issue 25's physics: the bearings in
their section's plane (presets' bearing_height), the substructure's longitudinal stiffness
under every bearing line (bridge.pier_stiffness 1e9 N/m, the fixed point too), the wagon
files' sticking stiffnesses from contact mechanics, friction limits from the same step's normal
force, and deck accelerations from interval means when outputs are decimated. The three cases
with friction elements (R1-nonlinear, braking-3-nonlinear, modal-freight-2) again with
``--add``, deliberately, when a sliding element's stop became an event decided by the force
balance (toolbox/system.py System._friction_stops; R1-nonlinear: raw deck peak -26 %, the
stick-slip spikes of Exudyn's switch; EN deck acceleration -2.1 %, bearing force +2.1 %). The
two cases with sliding friction again with ``--add``, deliberately, when a friction limit that
moved less than 1e-3 N from the written one was no longer written (issue 29,
toolbox/components/friction_limits.py WRITE_TOLERANCE): every metric within 3.2e-9 (R1-nonlinear
max deck acceleration +2.0e-9, braking-3-nonlinear EN deck acceleration at midspan +3.2e-9).
Regenerated again, deliberately, when the Newton Jacobian was renewed within 25 steps of a
wheel's re-targeting to the next segment (issue 29, toolbox/system.py System.finish_step): a
different Jacobian converges to a different iterate within the Newton tolerance. The cases with
wheels on the segment span moved by at most 3.9e-4 (R1-linear's hogging moment, 54 kN m); this
leaves out the values at round-off on a smooth track (Y/Q ~1e-11, the deck twist ~1e-9 rad).
Their EN deck accelerations moved by at most 1.2e-4. The moving-force, HSLM and modal cases
were unchanged. Against a solve to 1e-8, freight-1-linear's EN deck acceleration is now 2.4e-5
from it (8.2e-5 before) and its raw deck acceleration 1.4e-5 (2.5e-4 before); see
test_newton_convergence.py. moving-forces-modal depends on OpenBLAS's thread count at 3.6e-9
(its modes; with one thread, e.g. under taskset, this test fails): store it with the
machine's default threads, as here.
"""
from __future__ import annotations

import json
import math

import pytest

from tests.regression_cases import CASES, STORE, summaries

BEFORE = json.loads(STORE.read_text())


def _value(v):
    """A stored value: numbers, non-finite numbers stored as their repr, text metrics as text."""
    if isinstance(v, str):
        try:
            return float(v)
        except ValueError:
            return v
    return v


FLOOR = {"-": 1e-9, "N": 1e-3, "m": 1e-15, "m s-2": 1e-12}


@pytest.mark.slow
@pytest.mark.parametrize("name", list(CASES))
def test_summary_equals_before(name):
    from bridgetrain.catalogue import metric_unit

    after = summaries([name])[name]
    before = {k: _value(v) for k, v in BEFORE[name].items()}
    assert set(before) <= set(after), f"metrics lost: {set(before) - set(after)}"
    for key, b in before.items():
        a = after[key]
        if isinstance(b, str):
            assert a == b, (key, a, b)
        elif math.isnan(b):
            assert math.isnan(a), (key, a)
        else:
            assert a == pytest.approx(b, rel=1e-9, abs=FLOOR.get(metric_unit(key), 1e-15)), (key, a, b)
