"""Shared fixtures and helpers of the bridgetrain test suite."""
from __future__ import annotations

import numpy as np
import pytest

import bridgetrain as bt
from bridgetrain.models.moving_loads import segment_loads
from bridgetrain.pre_analysis import build_span


def static_midspan_deflection(case, x_loads, P=100e3):
    """Downward static midspan deflection [m] of the span of ``case`` (no dead load) for a single
    force P [N] at each position in ``x_loads`` [m], using the moving-load distribution rule."""
    system, ctx = build_span(case, gravity=False)
    span = ctx["span"]
    p, geo = case.span, span.geometry
    i = int(geo.segment_of(p.length / 2))
    sensor = system.body_sensor(span.handles.bodies[i], [p.length / 2 - geo.x_ref[i], 0, 0], "Position")
    system.assemble()
    out = []
    for x in x_loads:
        f, m = segment_loads(np.array([float(x)]), np.array([P]), geo)
        span.loads.add_segment_loads(f, m)
        span.loads.flush(system)
        system.solve_static()
        out.append(-system.sensor_value(sensor)[2])
    return np.array(out)


@pytest.fixture
def short_case():
    """The default case cut to 1 s of simulated time (fast CLI/HDF5 tests)."""
    return bt.Case.from_dict({"solver": {"end_time": 1.0}})
