"""The span: a girder cut into rigid segments joined by elastic 6-DOF links.

Discretisation
--------------
N segment reference points sit at x_i = i d, d = L/(N - 1), i = 0 .. N-1, on the span axis
(y = z = 0 at the bearing-line level of the centroid). Segment i is the piece of girder
[x_i - d/2, x_i + d/2] clipped to [0, L]: interior segments are d long, the two end segments d/2
with their centre of mass d/4 inside the span. The cut at x_i + d/2 between segments i and i+1 is
a 6-DOF elastic link. Putting the end reference points on the bearings means the supports
restrain a point of the girder, not a rigid piece of it: torsion and axial restraint converge
as O(1/N^2) like bending (with equal-length end segments the torsional frequency would be O(1/N)
too high, since the supports would clamp a rigid half segment).

Segment mass and inertia
------------------------
m_i = mu l_i; about the centre of mass J_xx = i_t l_i (i_t = torsional mass inertia per length),
J_yy = J_zz = m_i l_i^2 / 12 (rotary inertia of the girder's cross-section neglected, as in
Euler-Bernoulli theory); shifted to the reference point by Steiner's theorem (end segments).

Link stiffness (derivation)
---------------------------
A link stands for the girder between two reference points, length d. Under a constant bending
moment M the beam's curvature is M/EI, so the relative rotation over d is theta = M d / EI and
the rotational spring is k = EI/d. Likewise a constant axial force N gives u = N d / EA, a torque
T gives phi = T d / GJ, a shear force V gives a shear slip V d / (kappa G A). In the link frame
(x along the span, y lateral, z up), acting on the relative displacement (dx, dy, dz) and
relative Tait-Bryan rotation (rx, ry, rz) of the two segments at the cut:

    K = diag(EA/d, kGA_y/d, kGA_z/d, GJ/d, EI_vertical/d, EI_lateral/d)

(rotation about y bends the girder in the vertical x-z plane). K is symmetric positive definite,
the link's potential energy is (1/2) q^T K q. With GA_shear = 0 (Euler-Bernoulli) the shear
stiffness is taken as kGA = 1e4 pi^2 EI / L^2, which shifts the first frequency by 5e-5 relative
while keeping Newton well conditioned.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from bridgetrain.errors import ParameterError
from bridgetrain.models.damping import rayleigh_coefficients, upper_anchor_frequency

RIGID_SHEAR_FACTOR = 1.0e4  # kGA = factor * pi^2 EI / L^2 when GA_shear = 0


@dataclass(frozen=True)
class SpanParameters:
    """Span data, SI units: length [m], mass_per_length [kg/m], torsional_inertia [kg m2/m],
    EI_vertical, EI_lateral, GJ [N m2], EA, GA_shear [N] (0 = rigid), damping_ratio [-],
    damping_upper_frequency [Hz] (0 = automatic), bearing_spacing, bearing_height [m],
    bearing stiffnesses [N/m] (0 = rigid), track_eccentricity [m]."""

    length: float
    segments: int
    mass_per_length: float
    torsional_inertia: float
    EI_vertical: float
    EI_lateral: float
    GJ: float
    EA: float
    GA_shear: float = 0.0
    damping_ratio: float = 0.0
    damping_upper_frequency: float = 0.0
    bearing_spacing: float = 2.0
    bearing_height: float = 0.0
    bearing_stiffness_vertical: float = 0.0
    bearing_stiffness_lateral: float = 0.0
    bearing_stiffness_longitudinal: float = 0.0
    track_eccentricity: float = 0.0
    preset: str = ""

    def __post_init__(self):
        if self.segments < 2:
            raise ParameterError("bridge.segments", self.segments, "an integer >= 2")
        for name in ("length", "mass_per_length", "torsional_inertia", "EI_vertical",
                     "EI_lateral", "GJ", "EA"):
            if not getattr(self, name) > 0:
                raise ParameterError(f"bridge.{name}", getattr(self, name), "a number > 0")

    @classmethod
    def from_config(cls, bridge: dict) -> "SpanParameters":
        """Build from a resolved ``[bridge]`` table."""
        names = cls.__dataclass_fields__.keys()
        return cls(**{k: v for k, v in bridge.items() if k in names})

    # --- closed-form reference values (Euler-Bernoulli, simply supported) -----------------
    def euler_bernoulli_vertical(self, j: int = 1) -> float:
        """f_j = j^2 pi / (2 L^2) sqrt(EI/mu) [Hz], vertical bending."""
        return j * j * math.pi / (2 * self.length ** 2) * math.sqrt(self.EI_vertical / self.mass_per_length)


@dataclass
class SpanGeometry:
    """Reference x [m], length [m], mass [kg], centre-of-mass offset [m] and inertia tensor
    about the reference point [kg m2] of every segment, and the link length d [m]."""

    x_ref: np.ndarray
    lengths: np.ndarray
    masses: np.ndarray
    com_offsets: np.ndarray
    inertias: np.ndarray  # (N, 3, 3)
    d: float
    cuts: np.ndarray       # x of the N-1 links

    def segment_of(self, x) -> np.ndarray:
        """Index of the segment carrying the girder point(s) at x [m] (x inside [0, L])."""
        n = self.x_ref.size
        return np.clip(np.floor((np.asarray(x) + 0.5 * self.d) / self.d).astype(int), 0, n - 1)


def span_geometry(p: SpanParameters) -> SpanGeometry:
    """Segment geometry and inertia of the discretised span (see module docstring)."""
    n, L = p.segments, p.length
    d = L / (n - 1)
    x_ref = d * np.arange(n)
    lo, hi = np.clip(x_ref - d / 2, 0, L), np.clip(x_ref + d / 2, 0, L)
    lengths = hi - lo
    masses = p.mass_per_length * lengths
    com = 0.5 * (lo + hi) - x_ref
    inertias = np.zeros((n, 3, 3))
    for i in range(n):
        j_com = np.diag([p.torsional_inertia * lengths[i],
                         masses[i] * lengths[i] ** 2 / 12,
                         masses[i] * lengths[i] ** 2 / 12])
        c = np.array([com[i], 0.0, 0.0])
        inertias[i] = j_com + masses[i] * (c @ c * np.eye(3) - np.outer(c, c))  # Steiner
    return SpanGeometry(x_ref, lengths, masses, com, inertias, d, x_ref[:-1] + d / 2)


def link_stiffness(p: SpanParameters, d: float) -> np.ndarray:
    """6x6 link stiffness diag(EA, kGA_y, kGA_z, GJ, EI_vertical, EI_lateral)/d, units N/m and N m/rad."""
    def shear(ei):
        return p.GA_shear if p.GA_shear > 0 else RIGID_SHEAR_FACTOR * math.pi ** 2 * ei / p.length ** 2
    return np.diag([p.EA, shear(p.EI_lateral), shear(p.EI_vertical), p.GJ, p.EI_vertical, p.EI_lateral]) / d


def span_damping(p: SpanParameters) -> tuple[float, float, float, float]:
    """(alpha, beta, f_a, f_b): Rayleigh coefficients anchored at n0 (Euler-Bernoulli) and f_b."""
    n0 = p.euler_bernoulli_vertical(1)
    fb = upper_anchor_frequency(n0, p.damping_upper_frequency)
    alpha, beta = rayleigh_coefficients(p.damping_ratio, n0, fb)
    return alpha, beta, n0, fb


@dataclass
class SpanHandles:
    """System indices of the span's items, in segment order."""

    nodes: list = field(default_factory=list)
    bodies: list = field(default_factory=list)
    ref_markers: list = field(default_factory=list)   # frames at the reference points
    links: list = field(default_factory=list)
    dampers: list = field(default_factory=list)       # mass-proportional Rayleigh dampers
    force_loads: list = field(default_factory=list)
    torque_loads: list = field(default_factory=list)
    ground: int = -1
    ground_marker: int = -1


def add_span(system, p: SpanParameters, geometry: SpanGeometry, gravity: float) -> SpanHandles:
    """Add segments, links, Rayleigh dampers, gravity and (zero) load slots to a system
    (toolbox/system.py): one rigid body per segment, a 6-DOF spring-damper K = link_stiffness,
    D = beta K at every cut, alpha M to ground at every reference point."""
    h = SpanHandles()
    h.ground = system.add_ground()
    h.ground_marker = system.add_frame(h.ground, [0, 0, 0])
    alpha, beta, _, _ = span_damping(p)
    for i, x in enumerate(geometry.x_ref):
        J = geometry.inertias[i]
        node, body = system.add_rigid_body([float(x), 0, 0], float(geometry.masses[i]),
                                           [J[0, 0], J[1, 1], J[2, 2], J[1, 2], J[0, 2], J[0, 1]],
                                           center_of_mass=[float(geometry.com_offsets[i]), 0.0, 0.0])
        marker = system.add_frame(body, [0, 0, 0])
        h.nodes.append(node)
        h.bodies.append(body)
        h.ref_markers.append(marker)
        if gravity:
            system.add_gravity(body, gravity)
        h.force_loads.append(system.add_force(marker))
        h.torque_loads.append(system.add_torque(marker))
        if alpha > 0:
            # mass-proportional part alpha*M, lumped at the reference point
            gmark = system.add_frame(h.ground, [float(x), 0, 0])
            c = alpha * np.diag([geometry.masses[i]] * 3 + list(np.diag(J)))
            h.dampers.append(system.add_spring_damper(gmark, marker, np.zeros((6, 6)), c))
    K = link_stiffness(p, geometry.d)
    for i in range(len(geometry.x_ref) - 1):
        m0 = system.add_frame(h.bodies[i], [geometry.d / 2, 0, 0])
        m1 = system.add_frame(h.bodies[i + 1], [-geometry.d / 2, 0, 0])
        h.links.append(system.add_spring_damper(m0, m1, K, beta * K))
    return h
