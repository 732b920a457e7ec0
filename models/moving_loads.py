"""Moving axle forces on the segment chain (the EN 1991-2 moving-force idealisation).

An axle of load P [N] at x (0 <= x <= L) acts on the segment carrying the girder point x, as the
statically equivalent force and moment at that segment's reference point x_i:

    F = (0, 0, -P),    M = r x F = (-P e, P (x - x_i), 0),    r = (x - x_i, e, 0)

with e the lateral track eccentricity. As the axle crosses the cut between two segments the
load moves to the next segment; both segments meet at the cut through the link, so the response
is continuous (tests/unit/test_moving_loads.py). Axles before or after the span are on rigid
ground and load nothing.
"""
from __future__ import annotations

import numpy as np


def segment_loads(x_axles: np.ndarray, loads: np.ndarray, geometry, eccentricity: float = 0.0):
    """Force (N, 3) [N] and moment (N, 3) [N m] at the N segment reference points.

    Parameters
    ----------
    x_axles : (n_axles,) array, axle positions along the span [m]
    loads : (n_axles,) array, axle loads P > 0 [N] (acting downwards)
    geometry : SpanGeometry
    eccentricity : lateral offset e of the track from the span axis [m]
    """
    n = geometry.x_ref.size
    length = geometry.x_ref[-1]
    forces, moments = np.zeros((n, 3)), np.zeros((n, 3))
    on = (x_axles >= 0.0) & (x_axles <= length)
    if not np.any(on):
        return forces, moments
    x, p = x_axles[on], loads[on]
    seg = geometry.segment_of(x)
    np.add.at(forces[:, 2], seg, -p)
    np.add.at(moments[:, 0], seg, -p * eccentricity)
    np.add.at(moments[:, 1], seg, p * (x - geometry.x_ref[seg]))
    return forces, moments
