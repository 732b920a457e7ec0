"""Bearings of the span: separate objects, one per bearing, so later bearing laws can replace them.

Default layout of one span (simply supported, torsion restrained at both ends, statically
determinate otherwise); end A at x = 0, end B at x = L, left = +y (x forward, z up):

    A_left, A_right  at (0, +-b/2, -h): vertical (z)
    A_guide          at (0, 0, -h):     longitudinal fixed point (x) and lateral guide (y)
    B_left, B_right  at (L, +-b/2, -h): vertical (z)
    B_guide          at (L, 0, -h):     lateral guide (y); longitudinally free

Several spans (bearing lines A, B, C, ... at 0, L1, L1 + L2, ...): a continuous girder has the
vertical pair and a lateral guide on every line and its longitudinal fixed point on line A;
simply supported spans in a row have the layout above per girder, named by line and girder
where two girders meet (``B1_left`` the end of girder 1, ``B2_left`` the start of girder 2).

b = bridge.bearing_spacing, h = bridge.bearing_height. The longitudinal fixed point is elastic
with bridge.bearing_stiffness_longitudinal in series with its line's bridge.pier_stiffness (the
substructure); a sliding bearing while its friction sticks with sticking_stiffness. Each
restrained axis is either rigid (an
algebraic constraint, ObjectJointGeneric) or elastic with stiffness k [N/m]
(ObjectConnectorCartesianSpringDamper). The reaction is the force the bearing exerts on the
span, global axes [N]; its dead-load part is reported separately. Vertical bearings of a line
that is longitudinally free slide (``sliding``): the free-end friction acts there.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bridgetrain.nonlinear.contact_compliance import in_series

FREE = None  # an axis the bearing does not restrain


@dataclass(frozen=True)
class Bearing:
    """One bearing: name, reference point (segment index) it holds, its x, lateral y and height
    z [m], per axis (x, y, z): None = free, 0.0 = rigid, k > 0 = elastic [N/m], and whether it
    slides longitudinally (a vertical bearing of a longitudinally free line)."""

    name: str
    point: int
    x: float
    y: float
    z: float
    axes: tuple
    sliding: bool = False


def sticking_stiffness(p, sliding_on_line: int) -> float:
    """Longitudinal stiffness [N/m] of one sliding bearing while its friction sticks: its own
    (``sliding_bearing_stiffness``, the PTFE sheet in shear) in series with its share of its
    line's substructure (``pier_stiffness`` / the line's sliding bearings; exact for bearings
    of a line that stick together)."""
    pier = p.pier_stiffness / max(sliding_on_line, 1) if p.pier_stiffness > 0 else 0.0
    return in_series(p.sliding_bearing_stiffness, pier)


def _line(name: str, point: int, x: float, p, fixed: bool) -> list[Bearing]:
    b, h = p.bearing_spacing, p.bearing_height
    kv, kl = p.bearing_stiffness_vertical, p.bearing_stiffness_lateral
    kx = in_series(p.bearing_stiffness_longitudinal, p.pier_stiffness)   # the fixed point on its substructure
    return [Bearing(f"{name}_left", point, x, +b / 2, -h, (FREE, FREE, kv), not fixed),
            Bearing(f"{name}_right", point, x, -b / 2, -h, (FREE, FREE, kv), not fixed),
            Bearing(f"{name}_guide", point, x, 0.0, -h, (kx if fixed else FREE, kl, FREE))]


def default_bearings(p, geometry) -> list[Bearing]:
    """The default bearing layout for span parameters ``p`` on ``geometry`` (module docstring)."""
    letters = "ABCDEFGHIJKLMNOPQRSTUVWXYZ"
    out = []
    for line, (x, points) in enumerate(zip(geometry.supports, geometry.support_points)):
        letter = letters[line] if line < len(letters) else f"S{line}"
        if len(points) == 1:
            point = points[0]
            first = point == int(np.flatnonzero(geometry.girder == geometry.girder[point])[0])
            out += _line(letter, point, float(x), p, fixed=first and line == 0 or (first and not p.continuous))
        else:   # two girders meet: the end of one, the start of the next
            for point in points:
                g = int(geometry.girder[point])
                first = point == int(np.flatnonzero(geometry.girder == g)[0])
                out += _line(f"{letter}{g + 1}", point, float(x), p, fixed=first)
    return out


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
    """Add the bearings between ground and the segments on the bearing lines."""
    out = []
    for br in bearings:
        body = span_handles.bodies[br.point]
        x = br.x if br.point == 0 else float(geometry.x_ref[br.point])
        local = [0.0, br.y, br.z]  # the reference points sit on the bearing lines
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
