"""Rigid parts carried by a host body (a rigid attachment, e.g. a wagon's cargo): the host and
its parts move as one rigid body, so the parts get no coordinates of their own.

- ``lump``: mass, centre of mass and inertia of host and parts together, about the host's COG
  (parallel-axis theorem, J_P = J_G + m (|r|^2 E - r r^T), r from P to the part's COG G);
- ``rotation_xyz``: the rotation matrix of Tait-Bryan xyz angles, R = R_x(a) R_y(b) R_z(c) (the
  convention of Exudyn's NodeRigidBodyRxyz: global = R body);
- ``carried_load``: the force and moment a part puts on its host through the attachment at a
  point P, from the part's Newton-Euler equations: F = m (g - a_G),
  M_P = -(J_G alpha + omega x J_G omega) + (G - P) x F (J_G in body axes, about G).
SI units: m, kg, kg m2, s.
"""
from __future__ import annotations

import numpy as np


def inertia_tensor(principal) -> np.ndarray:
    """(3, 3) inertia tensor [kg m2] of (Jxx, Jyy, Jzz) or (Jxx, Jyy, Jzz, Jyz, Jxz, Jxy)."""
    j = np.zeros(6)
    j[:len(principal)] = principal
    return np.array([[j[0], j[5], j[4]], [j[5], j[1], j[3]], [j[4], j[3], j[2]]])


def lump(host, parts) -> tuple[float, np.ndarray, np.ndarray]:
    """(mass [kg], COG from the host's COG (3,) [m], inertia (Jxx, Jyy, Jzz, Jyz, Jxz, Jxy) about
    the host's COG [kg m2]) of a host body and its rigidly carried parts (BodySpec: mass, inertia
    about their own COG, COG position)."""
    mass = host.mass + sum(p.mass for p in parts)
    tensor = inertia_tensor(host.inertia)
    moment = np.zeros(3)
    for p in parts:
        r = np.subtract(p.position, host.position)
        tensor = tensor + inertia_tensor(p.inertia) + p.mass * (r @ r * np.eye(3) - np.outer(r, r))
        moment += p.mass * r
    j = tensor
    return float(mass), moment / mass, np.array([j[0, 0], j[1, 1], j[2, 2], j[1, 2], j[0, 2], j[0, 1]])


def rotation_xyz(angles: np.ndarray) -> np.ndarray:
    """(..., 3, 3) rotation matrices of Tait-Bryan angles (..., 3) [rad], R = R_x R_y R_z."""
    a = np.asarray(angles, dtype=float)
    ca, cb, cc = np.cos(a[..., 0]), np.cos(a[..., 1]), np.cos(a[..., 2])
    sa, sb, sc = np.sin(a[..., 0]), np.sin(a[..., 1]), np.sin(a[..., 2])
    r = np.empty(a.shape[:-1] + (3, 3))
    r[..., 0, 0] = cb * cc
    r[..., 0, 1] = -cb * sc
    r[..., 0, 2] = sb
    r[..., 1, 0] = ca * sc + sa * sb * cc
    r[..., 1, 1] = ca * cc - sa * sb * sc
    r[..., 1, 2] = -sa * cb
    r[..., 2, 0] = sa * sc - ca * sb * cc
    r[..., 2, 1] = sa * cc + ca * sb * sc
    r[..., 2, 2] = ca * cb
    return r


def carried_load(part, point, gravity: float, rotation: np.ndarray, acceleration: np.ndarray,
                 omega: np.ndarray, alpha: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(force (n, 3) [N], moment about ``point`` (n, 3) [N m]) that a rigidly carried ``part``
    (BodySpec) puts on its host, in the host's axes, at n instants from the host's rotation
    matrices (n, 3, 3), the part's COG acceleration (n, 3) [m s-2] and the host's angular
    velocity and acceleration (n, 3) [rad s-1, rad s-2], all global; ``point`` (3,) [m] the
    attachment point and ``gravity`` [m s-2] along -z (module docstring)."""
    rt = np.swapaxes(rotation, 1, 2)
    f_global = part.mass * (np.array([0.0, 0.0, -gravity]) - acceleration)
    force = np.einsum("nij,nj->ni", rt, f_global)
    j = inertia_tensor(part.inertia)
    w = np.einsum("nij,nj->ni", rt, omega)
    dw = np.einsum("nij,nj->ni", rt, alpha)
    lever = np.subtract(part.position, point)     # G - P, body axes (the reference orientation)
    moment = -(dw @ j.T + np.cross(w, w @ j.T)) + np.cross(lever, force)
    return force, moment
