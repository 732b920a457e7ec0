"""Stiffness of a stuck dry-friction interface from its physics (issue 25): the sticking stiffness
of every friction element is the compliance of the contact and the parts behind it, not a
regularisation constant.

Contact (elastic half-spaces in full stick, nominal circular contact of radius a; for a
rectangular face of area A the circle of the same area, a = sqrt(A / pi)):
- tangential (Mindlin 1949; Johnson, K.L. (1985) Contact Mechanics, CUP, Sec. 7.2, eq. 7.41):
  delta = Q / (8 a) ((2 - nu1) / G1 + (2 - nu2) / G2), so k_t = 8 a / ((2 - nu1)/G1 + (2 - nu2)/G2);
- torsional (Reissner-Sagoci: a bonded circular punch twisted on a half-space,
  T = (16/3) G a^3 beta; Johnson 1985, Sec. 7.5 for the no-slip torsion of a circular contact),
  two bodies in series: k_r = (16/3) a^3 / (1/G1 + 1/G2) [N m/rad].
Nominally flat, conforming faces are taken as fully in contact: the half-space values are an
upper bound (real faces are rough and softer). The parts behind the contact add their own
compliance in series (``in_series``), a beam or plate in shear G A_s / L where it dominates.

Steel: E = 210 GPa, nu = 0.3, G = E / (2 (1 + nu)) = 80.8 GPa (C: EN 1993-1-1, 3.2.6).
"""
from __future__ import annotations

import math

E_STEEL = 210e9                                # Pa, C: EN 1993-1-1 3.2.6
NU_STEEL = 0.3                                 # -, C: EN 1993-1-1 3.2.6
G_STEEL = E_STEEL / (2.0 * (1.0 + NU_STEEL))   # Pa


def in_series(*stiffnesses: float) -> float:
    """Stiffness of springs in series [N/m or N m/rad]: 1 / sum(1 / k) over the elastic ones
    (k > 0); k = 0 stands for a rigid part (left out), and 0 (rigid) is returned if none is
    elastic."""
    elastic = [float(k) for k in stiffnesses if k > 0]
    return 1.0 / sum(1.0 / k for k in elastic) if elastic else 0.0


def equivalent_radius(area: float) -> float:
    """Radius [m] of the circle of area ``area`` [m2]."""
    return math.sqrt(area / math.pi)


def tangential_contact_stiffness(area: float, g1: float = G_STEEL, nu1: float = NU_STEEL,
                                 g2: float = G_STEEL, nu2: float = NU_STEEL) -> float:
    """Mindlin's initial tangential stiffness [N/m] of a stuck contact of area ``area`` [m2]
    between two bodies (shear moduli [Pa], Poisson's ratios): 8 a / ((2 - nu1)/G1 + (2 - nu2)/G2)."""
    return 8.0 * equivalent_radius(area) / ((2.0 - nu1) / g1 + (2.0 - nu2) / g2)


def torsional_contact_stiffness(radius: float, g1: float = G_STEEL, g2: float = G_STEEL) -> float:
    """Torsional stiffness [N m/rad] of a stuck circular contact of radius ``radius`` [m]:
    (16/3) a^3 / (1/G1 + 1/G2)."""
    return 16.0 / 3.0 * radius ** 3 / (1.0 / g1 + 1.0 / g2)


def shear_stiffness(shear_area: float, length: float, g: float = G_STEEL) -> float:
    """Shear stiffness G A_s / L [N/m] of a part of shear area [m2] over ``length`` [m]."""
    return g * shear_area / length
