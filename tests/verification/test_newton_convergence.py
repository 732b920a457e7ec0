"""The default Newton settings give the converged answer: one loaded wagon crossing the default
span at 60 km/h (the regression case freight-1-linear: wheels re-targeted from segment to
segment at every joint) with the default relative tolerance 1e-6 against the same run solved
to 1e-8, 100 times tighter.

Reference: the same model's own converged solution (Newton's error falls geometrically; at
1e-8 it is two orders below the default's, so the difference is the default's error).
Tolerance: 1e-4 relative on the design quantities (EN deck acceleration, raw deck
acceleration, wheel unloading, deflection, bending moment). That is 1/200 of the 2 % the time
step study allows, and above the 5.5e-5 measured (wheel unloading; the EN deck acceleration
2.4e-5). Before the Jacobian was renewed after re-targeting (toolbox/system.py
System.finish_step; issue 29), the kept Jacobian still coupled a wheel to the segment it had
left. The raw deck acceleration was then 2.5e-4 off and failed this test (checked by setting
RETARGET_JACOBIAN_INTERVAL beyond the run's steps).
"""
from __future__ import annotations

import pytest

KEYS = ("max_acceleration_en1990", "max_acceleration", "max_wheel_unloading", "max_deflection", "max_moment")
CASE = {"train": {"kind": "freight", "wagons": 1}, "motion": {"speed": "60 km/h"}}


def _summary(relative_tolerance=None, monkeypatch=None):
    import bridgetrain as bt
    import bridgetrain.system as system_layer

    if relative_tolerance is not None:
        plain = system_layer.dynamic_settings

        def tighter(*args, **kwargs):
            settings = plain(*args, **kwargs)
            settings.timeIntegration.newton.relativeTolerance = relative_tolerance
            return settings
        monkeypatch.setattr(system_layer, "dynamic_settings", tighter)
    result = bt.run(bt.Case.from_dict(CASE))
    assert result.ok, result.message
    return {k: float(result.summary[k]) for k in KEYS}


@pytest.mark.slow
def test_default_newton_tolerance_is_converged(monkeypatch):
    default = _summary()
    converged = _summary(1e-8, monkeypatch)
    for key in KEYS:
        assert default[key] == pytest.approx(converged[key], rel=1e-4), (key, default[key], converged[key])
