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


def add_equivalent_loads(geometry, x, y, z, force, forces, moments) -> None:
    """Add point forces ``force`` (n, 3) [N] acting at (x, y, z) [m] (z from the span axis) to
    ``forces``/``moments`` (N, 3) as their statically equivalent force and moment M = r x F at the
    reference point of the segment carrying each x (r from that point)."""
    seg = geometry.segment_of(x)
    rx, ry, rz = x - geometry.x_ref[seg], y, z      # y, z: scalars or (n,)
    fx, fy, fz = force[:, 0], force[:, 1], force[:, 2]
    n = forces.shape[0]     # sums per segment in input order, as np.add.at (bincount: one pass each)
    for k, (f, m) in enumerate(((fx, ry * fz - rz * fy), (fy, rz * fx - rx * fz), (fz, rx * fy - ry * fx))):
        forces[:, k] += np.bincount(seg, f, n)
        moments[:, k] += np.bincount(seg, m, n)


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
    force = np.column_stack([np.zeros(x.size), np.zeros(x.size), -p])
    add_equivalent_loads(geometry, x, eccentricity, 0.0, force, forces, moments)
    return forces, moments


def write_segment_loads(mbs, handles, forces: np.ndarray, moments: np.ndarray, previous=None) -> np.ndarray:
    """Write per-segment force (N, 3) [N] and moment (N, 3) [N m] to the span's load slots: the
    segments loaded now or in ``previous`` (a boolean mask; None = all). Returns the mask of the
    segments loaded now."""
    active = np.any(forces != 0.0, axis=1) | np.any(moments != 0.0, axis=1)
    rows = range(forces.shape[0]) if previous is None else np.flatnonzero(active | previous)
    for i in rows:
        mbs.SetLoadParameter(handles.force_loads[i], "loadVector", forces[i].tolist())
        mbs.SetLoadParameter(handles.torque_loads[i], "loadVector", moments[i].tolist())
    return active
