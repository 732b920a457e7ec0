"""Static midspan deflection of a train on the span model: the reference of the DAF.

Linear statics of the same segment model as the dynamic runs (no dead load): the midspan
vertical displacement per unit vertical force F_z and per unit moments M_x, M_y at each segment
reference point (3 N static solutions) is the model's influence line; a train's axles at any
position act through the same statically equivalent segment loads as in the moving-force runs
(models/moving_loads.segment_loads), so
    w(s) = sum_i (F_z,i w_Fz,i + M_x,i w_Mx,i + M_y,i w_My,i),
and the static deflection is max over the positions s of the first axle of -w(s) [m].
DAF = max dynamic deflection / static deflection (EN 1991-2 6.4.6: (1 + phi) as defined by the
ratio of dynamic to static response).
"""
from __future__ import annotations

import numpy as np


_INFLUENCE: dict = {}   # span configuration -> influence coefficients (one per process)


def static_midspan_deflection(case, step: float = 0.05) -> float:
    """Largest static downward midspan deflection [m] of the case's axle loads over every position
    of the train on the span (first axle from 0 to L + train length, every ``step`` [m]).

    By superposition: the single-axle influence line w1(x) on an x grid of ``step`` (through
    the segment loads, as in the runs), then w(s) = sum_k P_k w1(s - d_k) for all s at once."""
    from bridgetrain.models.moving_loads import segment_loads

    from bridgetrain.pre_analysis import midspan_influence

    key = repr(sorted(case.config["bridge"].items()))
    if key not in _INFLUENCE:
        _INFLUENCE[key] = midspan_influence(case)
    influence, geo = _INFLUENCE[key]
    length = float(geo.x_ref[-1])
    e = case.span.track_eccentricity
    x = np.linspace(0.0, length, int(np.ceil(length / step)) + 1)
    w1 = np.empty(x.size)
    for j, xj in enumerate(x):
        f, m = segment_loads(np.array([xj]), np.array([1.0]), geo, e)
        w1[j] = np.sum(f[:, 2] * influence[:, 0] + m[:, 0] * influence[:, 1] + m[:, 1] * influence[:, 2])
    offsets, loads = np.asarray(case.axle_positions, float), np.asarray(case.axle_loads, float)
    s = np.arange(0.0, length + offsets[-1] + step, step)
    w = np.zeros(s.size)
    for d, p in zip(offsets, loads):
        w += p * np.interp(s - d, x, w1, left=0.0, right=0.0)
    return float(max(0.0, -w.min()))
