"""Section forces of the segment chain: forces and moments in the links, and between them.

Convention (the girder's local frame, x along the span): at a cut, the force and moment the
part beyond the cut (larger x) exerts on the part before it, i.e. on the positive face of the
left part — N = F_x (tension +), V_y = F_y, V_z = F_z, T = M_x, M_z — except the vertical bending
moment, given sagging positive: M_y = -(moment about y on the positive face). Equilibrium of a
piece of girder without loads in it gives dM_y/dx = -V_z and dM_z/dx = -V_y (so V_z < 0 left
of a downward point load on a simply supported span).

Between two links a segment carries its loads at its reference point (the statically
equivalent loads of models/moving_loads.py), so from a link to the reference point the moments
vary linearly with the link's shear: M_y(x) = M_y,link - V_z,link (x - x_link), and likewise
M_z; N, V and T are those of the nearer link. At a reference point both neighbouring links give
the same value in statics (a point load there): the mean of the two is used. Exact for loads at
the reference points in statics; distributed inertia inside a segment gives an O(d) error.
"""
from __future__ import annotations

import numpy as np


def link_positions(x_ref: np.ndarray) -> np.ndarray:
    """x [m] of the links: the cuts midway between consecutive reference points."""
    x_ref = np.asarray(x_ref, dtype=float)
    return 0.5 * (x_ref[:-1] + x_ref[1:])


def _transfer(force: np.ndarray, moment: np.ndarray, dx) -> np.ndarray:
    """Moments (..., 3) moved from a link by dx [m] along the span (no load in between)."""
    out = np.array(moment, dtype=float, copy=True)
    out[..., 1] -= force[..., 2] * dx      # M_y sagging: dM_y/dx = -V_z
    out[..., 2] -= force[..., 1] * dx      # dM_z/dx = -V_y
    return out


def section_forces_at(x_links: np.ndarray, force: np.ndarray, moment: np.ndarray, x: float):
    """(force (..., 3) [N], moment (..., 3) [N m]) at a point x [m] of the span, from the link
    values ``force``/``moment`` (..., n_links, 3) (module docstring: nearer link, moment moved by
    its shear; at a reference point the mean from both sides)."""
    x_links = np.asarray(x_links, dtype=float)
    length_left, length_right = x_links[0], x_links[-1]
    if x <= length_left:
        k = 0
    elif x >= length_right:
        k = x_links.size - 1
    else:
        right = int(np.searchsorted(x_links, x))
        left = right - 1
        mid = 0.5 * (x_links[left] + x_links[right])     # the reference point between them
        if np.isclose(x, mid, rtol=0.0, atol=1e-9):
            m_left = _transfer(force[..., left, :], moment[..., left, :], x - x_links[left])
            m_right = _transfer(force[..., right, :], moment[..., right, :], x - x_links[right])
            return 0.5 * (force[..., left, :] + force[..., right, :]), 0.5 * (m_left + m_right)
        k = left if x < mid else right
    return force[..., k, :].copy(), _transfer(force[..., k, :], moment[..., k, :], x - x_links[k])


def reference_point_moments(x_ref: np.ndarray, force: np.ndarray, moment: np.ndarray) -> np.ndarray:
    """Moments (..., n_ref, 3) [N m] at every inner reference point (the peaks of the bending
    moment under point loads), from the link values (..., n_links, 3); the two end points,
    on the bearing lines, get their nearer link's value moved to them."""
    x_links = link_positions(x_ref)
    out = [section_forces_at(x_links, force, moment, float(x))[1] for x in x_ref]
    return np.stack(out, axis=-2)
