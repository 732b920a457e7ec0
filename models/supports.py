"""Bearings of the span: separate objects, one per bearing, so later bearing laws can replace them.

Default layout (simply supported, torsion restrained at both ends, statically determinate
otherwise); end A at x = 0, end B at x = L, left = +y (x forward, z up):

    A_left, A_right  at (0, +-b/2, -h): vertical (z)
    A_guide          at (0, 0, -h):     longitudinal fixed point (x) and lateral guide (y)
    B_left, B_right  at (L, +-b/2, -h): vertical (z)
    B_guide          at (L, 0, -h):     lateral guide (y); longitudinally free

b = bridge.bearing_spacing, h = bridge.bearing_height. Each restrained axis is either rigid (an
algebraic constraint, ObjectJointGeneric) or elastic with stiffness k [N/m]
(ObjectConnectorCartesianSpringDamper). The reaction is the force the bearing exerts on the
span, global axes [N]; its dead-load part is reported separately.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

FREE = None  # an axis the bearing does not restrain


@dataclass(frozen=True)
class Bearing:
    """One bearing: name, end (0 = A at x = 0, 1 = B at x = L), lateral y [m], height z [m]
    and per axis (x, y, z): None = free, 0.0 = rigid, k > 0 = elastic [N/m]."""

    name: str
    end: int
    y: float
    z: float
    axes: tuple


def default_bearings(p) -> list[Bearing]:
    """The default bearing layout for span parameters ``p`` (see module docstring)."""
    b, h = p.bearing_spacing, p.bearing_height
    kv, kl, kx = p.bearing_stiffness_vertical, p.bearing_stiffness_lateral, p.bearing_stiffness_longitudinal
    return [
        Bearing("A_left", 0, +b / 2, -h, (FREE, FREE, kv)),
        Bearing("A_right", 0, -b / 2, -h, (FREE, FREE, kv)),
        Bearing("A_guide", 0, 0.0, -h, (kx, kl, FREE)),
        Bearing("B_left", 1, +b / 2, -h, (FREE, FREE, kv)),
        Bearing("B_right", 1, -b / 2, -h, (FREE, FREE, kv)),
        Bearing("B_guide", 1, 0.0, -h, (FREE, kl, FREE)),
    ]


@dataclass
class BearingHandles:
    """System objects of one bearing: the joint (rigid axes) and/or the springs (elastic axes),
    each with the name of its force output and the sign that turns it into the force on the span.
    The ground marker frame is the global frame, so the joint's local force is global."""

    bearing: Bearing
    objects: list  # [BearingObject]


@dataclass(frozen=True)
class BearingObject:
    """One system object of a bearing, its force output and the sign giving the force on the span."""

    index: int
    output: str
    sign: float


def add_bearings(system, span_handles, geometry, bearings) -> list[BearingHandles]:
    """Add the bearings between ground and the end segments."""
    out = []
    length = float(geometry.x_ref[-1])
    for br in bearings:
        body = span_handles.bodies[0 if br.end == 0 else -1]
        x = 0.0 if br.end == 0 else length
        local = [0.0, br.y, br.z]  # end reference points sit on the bearing lines
        objs = []
        rigid = [1 if k == 0.0 else 0 for k in br.axes]
        if any(rigid):
            mg = system.add_frame(span_handles.ground, [x, br.y, br.z])
            mb = system.add_frame(body, local)
            objs.append(BearingObject(system.add_joint(mg, mb, rigid + [0, 0, 0]), "ForceLocal", -1.0))
        springs = [k if (k is not None and k > 0) else 0.0 for k in br.axes]
        if any(springs):
            mg = system.add_point(span_handles.ground, [x, br.y, br.z])
            mb = system.add_point(body, local)
            objs.append(BearingObject(system.add_cartesian_spring(mg, mb, springs), "Force", -1.0))
        out.append(BearingHandles(br, objs))
    return out


def restrained_axes(bearings) -> np.ndarray:
    """(k, 3) mask of the axes each bearing restrains (rigid or elastic)."""
    return np.array([[a is not None for a in b.axes] for b in bearings])


def bearing_reaction(system, handles: BearingHandles) -> np.ndarray:
    """Current force [N] of one bearing on the span, global x, y, z."""
    return sum((o.sign * np.asarray(system.output(o.index, o.output), dtype=float) for o in handles.objects),
               np.zeros(3))
