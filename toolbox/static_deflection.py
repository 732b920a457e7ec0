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


_LINK_INFLUENCE: dict = {}


def static_section_maxima(case, step: float = 0.05) -> tuple[float, float]:
    """(largest static sagging M_y [N m] over the links and the inner reference points, largest
    static |V_z| [N] in the links) of the case's axle loads over every position of the train on
    the span, by superposition of the single-axle influence lines (pre_analysis.link_influence),
    as static_midspan_deflection does for the deflection."""
    from bridgetrain.models.moving_loads import segment_loads
    from bridgetrain.models.section_forces import reference_point_moments
    from bridgetrain.pre_analysis import link_influence

    key = repr(sorted(case.config["bridge"].items()))
    if key not in _LINK_INFLUENCE:
        _LINK_INFLUENCE[key] = link_influence(case)
    influence, geo = _LINK_INFLUENCE[key]
    length = float(geo.x_ref[-1])
    e = case.span.track_eccentricity
    x = np.linspace(0.0, length, int(np.ceil(length / step)) + 1)
    s1 = np.empty((x.size, influence.shape[2], 6))
    for j, xj in enumerate(x):
        f, m = segment_loads(np.array([xj]), np.array([1.0]), geo, e)
        s1[j] = (np.einsum("i,ilk->lk", f[:, 2], influence[:, 0]) + np.einsum("i,ilk->lk", m[:, 0], influence[:, 1])
                 + np.einsum("i,ilk->lk", m[:, 1], influence[:, 2]))
    offsets, loads = np.asarray(case.axle_positions, float), np.asarray(case.axle_loads, float)
    s = np.arange(0.0, length + offsets[-1] + step, step)
    total = np.zeros((s.size, influence.shape[2], 6))
    flat = s1.reshape(x.size, -1)
    for d, p in zip(offsets, loads):
        pos = s - d
        inside = (pos >= 0.0) & (pos <= length)
        if np.any(inside):
            w = np.array([np.interp(pos[inside], x, flat[:, c]) for c in range(flat.shape[1])]).T
            total[inside] += p * w.reshape(-1, influence.shape[2], 6)
    forces, moments = total[..., :3], total[..., 3:]
    m_ref = reference_point_moments(geo.x_ref, forces, moments)[..., 1:-1, 1]
    max_moment = float(max(0.0, moments[..., 1].max(), m_ref.max() if m_ref.size else 0.0))
    return max_moment, float(np.abs(forces[..., 2]).max())
