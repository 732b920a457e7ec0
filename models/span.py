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

Real girders
------------
``sections``: pieces [from, to] of the girder with their own mass_per_length, torsional_inertia,
EI_vertical, EI_lateral, GJ, EA (the rest of the girder takes the preset's values). ``spans``:
the lengths of several spans in a row (bearing lines at 0, L1, L1 + L2, ...), either one girder
continuous over the intermediate bearings or simply supported girders, each with its own
bearings. The girder is divided into pieces at the bearing lines and the section boundaries;
the N reference points are shared among the pieces by length (largest remainder, at least one
interval a piece, two a span), uniform within a piece, with a reference point on every bearing
line and every section boundary (two at an intermediate bearing of simply supported spans,
one per girder). Cuts stay midway between reference points, so every link lies inside one
section and represents it as in the prismatic chain; the segment around a boundary carries
the mass of both sides (integrated over its pieces). Measured on a stepped 27 m span: cuts *at*
the boundaries (off midway) converged as O(1/N) (f1 error 2.3e-3 at N = 21); reference points
at the boundaries converge as the prismatic chain (tests/verification/test_real_girders.py).
Segment mass, centre of mass and inertia are integrated over the pieces of the segment; a
link's stiffness is that of the girder between its reference points,

    k = 1 / integral_{x_i}^{x_i+1} dx / EI(x)      (EA, GJ, kGA alike),

which is EI/d for a prismatic link.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from bridgetrain.errors import ParameterError
from bridgetrain.models.damping import rayleigh_coefficients, upper_anchor_frequency
from bridgetrain.models.supports import SupportLine

RIGID_SHEAR_FACTOR = 1.0e4  # kGA = factor * pi^2 EI / L^2 when GA_shear = 0
SECTION_KEYS = ("mass_per_length", "torsional_inertia", "EI_vertical", "EI_lateral", "GJ", "EA")
# EN 1991-2 Table 6.2 case 5.1: L_phi = k L_mean for continuous girders of n spans
CONTINUOUS_LENGTH_FACTOR = {2: 1.2, 3: 1.3, 4: 1.4}   # 1.5 for n >= 5


@dataclass(frozen=True)
class Section:
    """A piece [start, end] [m] of the girder with its own section values (SI units, keys of
    SECTION_KEYS; those not given are the girder's)."""

    start: float
    end: float
    values: tuple = ()        # ((key, value), ...)

    def get(self, key: str, default: float) -> float:
        """The piece's value of section key ``key`` (SI), else ``default`` (the girder's)."""
        return dict(self.values).get(key, default)


@dataclass(frozen=True)
class SpanParameters:
    """Span data, SI units: length [m] (the whole girder: sum of ``spans`` if given),
    mass_per_length [kg/m], torsional_inertia [kg m2/m], EI_vertical, EI_lateral, GJ [N m2],
    EA, GA_shear [N] (0 = rigid), damping_ratio [-], damping_upper_frequency [Hz] (0 =
    automatic), bearing_spacing, bearing_height [m], bearing and pier stiffnesses [N/m] (0 = rigid),
    track_eccentricity [m]; ``sections`` (Section, ...), ``spans`` (m, ...; empty = one span of
    ``length``), ``continuous`` (one girder over the intermediate bearings, else simply
    supported spans in a row), ``supports`` (models/supports.py SupportLine per bearing line:
    the fixed points, substructure stiffness and bearing friction of ``[bridge] supports``)."""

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
    pier_stiffness: float = 0.0
    sliding_bearing_stiffness: float = 2.0e9
    track_eccentricity: float = 0.0
    preset: str = ""
    sections: tuple = ()
    spans: tuple = ()
    continuous: bool = True
    supports: tuple = ()      # (SupportLine, ...) one per bearing line, or () = the default layout

    def __post_init__(self):
        if self.segments < 2:
            raise ParameterError("bridge.segments", self.segments, "an integer >= 2")
        for name in ("length", "mass_per_length", "torsional_inertia", "EI_vertical",
                     "EI_lateral", "GJ", "EA"):
            if not getattr(self, name) > 0:
                raise ParameterError(f"bridge.{name}", getattr(self, name), "a number > 0")

    @classmethod
    def from_config(cls, bridge: dict) -> SpanParameters:
        """Build from a resolved ``[bridge]`` table."""
        names = cls.__dataclass_fields__.keys()
        kw = {k: v for k, v in bridge.items() if k in names}
        kw["sections"] = tuple(Section(float(t["from"]), float(t["to"]),
                                       tuple((k, float(t[k])) for k in SECTION_KEYS if k in t))
                               for t in (bridge.get("sections") or ()))
        kw["spans"] = tuple(float(v) for v in (bridge.get("spans") or ()))
        kw["continuous"] = bool(bridge.get("continuous", True))
        kw["supports"] = tuple(SupportLine.from_table(t) for t in (bridge.get("supports") or ()))
        factor = float(bridge.get("mass_factor", 1.0))
        if factor != 1.0:       # a mass bound (EN 1991-2 6.4.6.3.2): the girder's mass and inertia scaled
            kw["mass_per_length"] = kw["mass_per_length"] * factor
            kw["torsional_inertia"] = kw["torsional_inertia"] * factor
            kw["sections"] = tuple(Section(sec.start, sec.end, tuple(
                (k, v * factor if k in ("mass_per_length", "torsional_inertia") else v) for k, v in sec.values))
                for sec in kw["sections"])
        return cls(**kw)

    # --- the girder along x ---------------------------------------------------------------
    def span_lengths(self) -> tuple:
        """Lengths [m] of the spans in a row (one span: (length,))."""
        return self.spans if len(self.spans) > 0 else (self.length,)

    def support_positions(self) -> np.ndarray:
        """x [m] of the bearing lines: 0, L1, L1 + L2, ..."""
        return np.concatenate([[0.0], np.cumsum(self.span_lengths())])

    def prismatic(self) -> bool:
        """True for one span of one section (the closed forms apply)."""
        return len(self.span_lengths()) == 1 and len(self.sections) == 0

    def value_at(self, key: str, x: float) -> float:
        """Section value ``key`` (SECTION_KEYS) of the girder at x [m] (a section's own value
        inside it, at a boundary the section starting there)."""
        for sec in self.sections:
            if sec.start <= x < sec.end:
                return sec.get(key, getattr(self, key))
        return getattr(self, key)

    def pieces(self, a: float, b: float) -> list:
        """[(x0, x1)] pieces of [a, b] [m] that each lie in one section."""
        cuts = sorted({a, b, *(v for sec in self.sections for v in (sec.start, sec.end) if a < v < b)})
        return list(zip(cuts[:-1], cuts[1:]))

    # --- closed-form and transfer-matrix reference values ----------------------------------
    def euler_bernoulli_vertical(self, j: int = 1) -> float:
        """f_j = j^2 pi / (2 L^2) sqrt(EI/mu) [Hz], vertical bending of a prismatic simply
        supported span of ``length``."""
        return j * j * math.pi / (2 * self.length ** 2) * math.sqrt(self.EI_vertical / self.mass_per_length)

    def vertical_frequency(self, j: int = 1) -> float:
        """The j-th vertical bending frequency [Hz] of the girder as a Euler-Bernoulli beam: the
        closed form for a prismatic span, else the transfer-matrix solution
        (models/beam_frequencies.py); for simply supported spans in a row, of the first span."""
        if self.prismatic():
            return self.euler_bernoulli_vertical(j)
        from bridgetrain.models.beam_frequencies import girder_frequencies
        return float(girder_frequencies(self, j)[j - 1])

    def lateral_frequency(self, j: int = 1) -> float:
        """The j-th lateral bending frequency [Hz] of the girder (EI_lateral), pinned laterally at
        every bearing line (the default bearings guide y on every line): the closed form
        j^2 pi / (2 L^2) sqrt(EI_lateral / mu) for a prismatic span, else the transfer matrix."""
        if self.prismatic():
            return j * j * math.pi / (2 * self.length ** 2) * math.sqrt(self.EI_lateral / self.mass_per_length)
        from bridgetrain.models.beam_frequencies import girder_frequencies
        return float(girder_frequencies(self, j, stiffness="EI_lateral")[j - 1])

    def loaded_length(self) -> float:
        """Length [m] of the girder whose bearings take the EN 1991-2 6.5.3 braking and traction
        forces: the whole continuous girder, or the first of simply supported spans in a row."""
        return float(self.length if self.continuous else self.span_lengths()[0])

    def determinant_length(self) -> float:
        """EN 1991-2 6.4.5.3 L_phi [m]: the span (simply supported; in a row of simply
        supported spans the first span, the one whose midspan is checked); continuous girders of
        n spans: k L_mean, k = 1.2, 1.3, 1.4, 1.5 for n = 2, 3, 4, >= 5, at least the longest
        span (Table 6.2 case 5.1)."""
        spans = self.span_lengths()
        if len(spans) == 1 or not self.continuous:
            return float(spans[0])
        k = CONTINUOUS_LENGTH_FACTOR.get(len(spans), 1.5)
        return float(max(k * float(np.mean(spans)), max(spans)))


@dataclass
class SpanGeometry:
    """Reference x [m], extent [lo, hi] [m], length [m], mass [kg], centre-of-mass offset [m] and
    inertia tensor about the reference point [kg m2] of every segment; girder index of every
    segment; per link: x of its cut [m], the two segments it joins and the local x [m] of the
    cut on each; the mean reference spacing d [m]; the bearing lines' x [m] and, per bearing
    line, the segments whose reference point sits on it."""

    x_ref: np.ndarray
    lengths: np.ndarray
    masses: np.ndarray
    com_offsets: np.ndarray
    inertias: np.ndarray  # (N, 3, 3)
    d: float
    cuts: np.ndarray       # x of the links
    lo: np.ndarray
    hi: np.ndarray
    pairs: np.ndarray                # (n_links, 2) segment indices
    link_offsets: np.ndarray         # (n_links, 2) local x of the cut on each segment
    girder: np.ndarray
    supports: np.ndarray
    support_points: tuple = ()
    uniform: bool = False            # one prismatic girder, reference points every d

    def inner_points(self) -> np.ndarray:
        """Mask of the reference points with a link on both sides (not a girder end)."""
        n = self.x_ref.size
        return np.isin(np.arange(n), self.pairs[:, 0]) & np.isin(np.arange(n), self.pairs[:, 1])

    def segment_of(self, x) -> np.ndarray:
        """Index of the segment carrying the girder point(s) at x [m] (at a cut, the segment
        after it; points before the span get the first segment, points after it the last)."""
        if self.uniform:    # the uniform chain's formula (bit-identical results at the cuts)
            n = self.x_ref.size
            return np.minimum(np.maximum(np.floor((np.asarray(x) + 0.5 * self.d) / self.d).astype(int), 0), n - 1)
        return np.searchsorted(self.hi[:-1], np.asarray(x), side="right")


def _share(total: int, lengths, least) -> list[int]:
    """Split ``total`` intervals among pieces by length (largest remainder, >= least each)."""
    lengths = np.asarray(lengths, dtype=float)
    least = np.broadcast_to(np.asarray(least, dtype=int), lengths.shape)
    exact = total * lengths / lengths.sum()
    n = np.maximum(np.floor(exact).astype(int), least)
    while n.sum() > total:
        n[np.argmax(np.where(n > least, n - exact, -np.inf))] -= 1
    while n.sum() < total:
        n[np.argmax(exact - n)] += 1
    return [int(v) for v in n]


def _regions(p: SpanParameters) -> list[tuple[float, float, int, bool]]:
    """(start, end, girder, whole span) of the pieces between consecutive bearing lines and
    section boundaries."""
    starts = p.support_positions()
    bounds = sorted({v for sec in p.sections for v in (sec.start, sec.end)})
    out = []
    for j, (a, b) in enumerate(zip(starts[:-1], starts[1:])):
        inner = [v for v in bounds if a + 1e-9 < v < b - 1e-9]
        edges = [a, *inner, b]
        for x0, x1 in zip(edges[:-1], edges[1:]):
            out.append((float(x0), float(x1), 0 if p.continuous else j, not inner))
    return out


def girder_pieces(p: SpanParameters) -> list[tuple[float, float, int, bool]]:
    """(start, end [m], girder, whole span) of the pieces of the girder between consecutive
    bearing lines and section boundaries, in order along x."""
    return _regions(p)


def segments_needed(p: SpanParameters) -> int:
    """The least number of reference points (bridge.segments) the girder's spans and sections
    allow: a point on every bearing line and section boundary (two where simply supported
    girders meet), at least one interval in every piece between them and two in every span
    without an inner section boundary (module docstring)."""
    if p.prismatic():
        return 2
    regions = _regions(p)
    return sum(2 if whole else 1 for _, _, _, whole in regions) + len({g for _, _, g, _ in regions})


def _reference_points(p: SpanParameters) -> tuple[np.ndarray, np.ndarray]:
    """(x_ref, girder index) of the N reference points (module docstring)."""
    if p.prismatic():
        d = p.length / (p.segments - 1)
        return d * np.arange(p.segments), np.zeros(p.segments, dtype=int)
    regions = _regions(p)
    girders = sorted({g for _, _, g, _ in regions})
    intervals = p.segments - len(girders)
    least = [2 if whole else 1 for _, _, _, whole in regions]
    if intervals < sum(least):
        raise ParameterError("bridge.segments", p.segments,
                             f"an integer >= {segments_needed(p)} for {len(p.span_lengths())} span(s) "
                             f"with {len(regions)} pieces between bearings and section boundaries")
    n = _share(intervals, [b - a for a, b, _, _ in regions], least)
    x: list[float] = []
    g: list[int] = []
    for (a, b, girder, _), k in zip(regions, n):
        if not g or g[-1] != girder:          # a girder's first point
            x.append(a)
            g.append(girder)
        x += [a + (b - a) * i / k for i in range(1, k)] + [b]
        g += [girder] * k
    return np.array(x), np.array(g, dtype=int)


def span_geometry(p: SpanParameters) -> SpanGeometry:
    """Segment geometry and inertia of the discretised girder (see module docstring)."""
    x_ref, girder = _reference_points(p)
    n = x_ref.size
    pairs = np.array([(i, i + 1) for i in range(n - 1) if girder[i] == girder[i + 1]], dtype=int).reshape(-1, 2)
    d = p.length / (n - 1)
    if p.prismatic():    # the formulas of the uniform chain, so its numbers stay bit-identical
        cuts = x_ref[:-1] + d / 2
        lo, hi = np.clip(x_ref - d / 2, 0, p.length), np.clip(x_ref + d / 2, 0, p.length)
    else:
        cuts = 0.5 * (x_ref[pairs[:, 0]] + x_ref[pairs[:, 1]])
        lo, hi = x_ref.copy(), x_ref.copy()
        lo[pairs[:, 1]] = cuts
        hi[pairs[:, 0]] = cuts
    lengths = hi - lo
    masses, com, inertias = np.zeros(n), np.zeros(n), np.zeros((n, 3, 3))
    for i in range(n):
        if p.prismatic():
            masses[i] = p.mass_per_length * lengths[i]
            com[i] = 0.5 * (lo[i] + hi[i]) - x_ref[i]
            j_com = np.diag([p.torsional_inertia * lengths[i], masses[i] * lengths[i] ** 2 / 12,
                             masses[i] * lengths[i] ** 2 / 12])
        else:
            pieces = p.pieces(lo[i], hi[i])
            mu = np.array([p.value_at("mass_per_length", 0.5 * (a + b)) for a, b in pieces])
            it = np.array([p.value_at("torsional_inertia", 0.5 * (a + b)) for a, b in pieces])
            ell = np.array([b - a for a, b in pieces])
            mid = np.array([0.5 * (a + b) for a, b in pieces])
            m = mu * ell
            masses[i] = m.sum()
            xc = float((m * mid).sum() / masses[i])
            com[i] = xc - x_ref[i]
            j_bend = float((m * ell ** 2 / 12 + m * (mid - xc) ** 2).sum())
            j_com = np.diag([float((it * ell).sum()), j_bend, j_bend])
        c = np.array([com[i], 0.0, 0.0])
        inertias[i] = j_com + masses[i] * (c @ c * np.eye(3) - np.outer(c, c))  # Steiner
    offsets = (np.column_stack([np.full(pairs.shape[0], d / 2), np.full(pairs.shape[0], -d / 2)]) if p.prismatic()
               else np.column_stack([cuts - x_ref[pairs[:, 0]], cuts - x_ref[pairs[:, 1]]]))
    supports = p.support_positions()
    support_points = tuple(tuple(int(i) for i in np.flatnonzero(np.isclose(x_ref, xs, rtol=0.0, atol=1e-9)))
                           for xs in supports)
    return SpanGeometry(x_ref, lengths, masses, com, inertias, d, cuts, lo, hi, pairs, offsets, girder,
                        supports, support_points, p.prismatic())


def _shear(p: SpanParameters, ei: float) -> float:
    shortest = min(p.span_lengths())
    return p.GA_shear if p.GA_shear > 0 else RIGID_SHEAR_FACTOR * math.pi ** 2 * ei / shortest ** 2


def link_stiffness(p: SpanParameters, d: float) -> np.ndarray:
    """6x6 link stiffness diag(EA, kGA_y, kGA_z, GJ, EI_vertical, EI_lateral)/d of a prismatic
    girder, units N/m and N m/rad."""
    return np.diag([p.EA, _shear(p, p.EI_lateral), _shear(p, p.EI_vertical), p.GJ, p.EI_vertical, p.EI_lateral]) / d


def link_stiffnesses(p: SpanParameters, geometry: SpanGeometry) -> np.ndarray:
    """(n_links, 6) diagonal link stiffnesses [N/m, N m/rad]: 1 / sum over the girder pieces
    between the two reference points of length / (EA, kGA_y, kGA_z, GJ, EI_vertical, EI_lateral)."""
    out = np.zeros((geometry.pairs.shape[0], 6))
    for k, (i0, i1) in enumerate(geometry.pairs):
        a, b = geometry.x_ref[i0], geometry.x_ref[i1]
        if p.prismatic():
            out[k] = np.diag(link_stiffness(p, geometry.d))
            continue
        if not p.sections:
            out[k] = np.diag(link_stiffness(p, b - a))
            continue
        flex = np.zeros(6)
        for x0, x1 in p.pieces(a, b):
            xm = 0.5 * (x0 + x1)
            ei_v, ei_l = p.value_at("EI_vertical", xm), p.value_at("EI_lateral", xm)
            flex += (x1 - x0) / np.array([p.value_at("EA", xm), _shear(p, ei_l), _shear(p, ei_v),
                                          p.value_at("GJ", xm), ei_v, ei_l])
        out[k] = 1.0 / flex
    return out


def span_damping(p: SpanParameters) -> tuple[float, float, float, float]:
    """(alpha, beta, f_a, f_b): Rayleigh coefficients anchored at n0 (vertical_frequency) and f_b."""
    n0 = p.vertical_frequency(1)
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
    (toolbox/system.py): one rigid body per segment, a 6-DOF spring-damper K = link_stiffnesses,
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
    for (i0, i1), (a, b), k in zip(geometry.pairs, geometry.link_offsets, link_stiffnesses(p, geometry)):
        m0 = system.add_frame(h.bodies[i0], [float(a), 0, 0])
        m1 = system.add_frame(h.bodies[i1], [float(b), 0, 0])
        K = np.diag(k)
        h.links.append(system.add_spring_damper(m0, m1, K, beta * K))
    return h
