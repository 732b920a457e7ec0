"""Shared fixtures and helpers of the bridgetrain test suite."""
from __future__ import annotations

import numpy as np
import pytest

import bridgetrain as bt
from bridgetrain import exudyn_adapter as xa
from bridgetrain.models.moving_loads import segment_loads
from bridgetrain.simulation import apply_segment_loads, build_span_model


def static_midspan_deflection(case, x_loads, P=100e3):
    """Downward static midspan deflection [m] of the span of ``case`` (no dead load) for a single
    force P [N] at each position in ``x_loads`` [m], using the moving-load distribution rule."""
    model = build_span_model(case, gravity=False)
    p, geo = case.span, model.geometry
    i = int(geo.segment_of(p.length / 2))
    sensor = xa.body_sensor(model.mbs, model.handles.bodies[i], [p.length / 2 - geo.x_ref[i], 0, 0], xa.OVT.Position)
    model.mbs.Assemble()
    out = []
    for x in x_loads:
        f, m = segment_loads(np.array([float(x)]), np.array([P]), geo)
        apply_segment_loads(model, f, m)
        xa.solve_static(model.mbs)
        out.append(-xa.sensor_value(model.mbs, sensor)[2])
    return np.array(out)


@pytest.fixture
def short_case():
    """The default case cut to 1 s of simulated time (fast CLI/HDF5 tests)."""
    return bt.Case.from_dict({"solver": {"end_time": 1.0}})
