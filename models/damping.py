"""Rayleigh damping of the span: C = alpha M + beta K.

The two coefficients give the target damping ratio zeta at two anchor frequencies f_a and f_b
(Chopra, Dynamics of Structures, eq. 11.4.9):

    alpha = 2 zeta w_a w_b / (w_a + w_b),    beta = 2 zeta / (w_a + w_b),   w = 2 pi f

and any mode of circular frequency w then has zeta(w) = alpha / (2 w) + beta w / 2:
below f_a and above f_b a mode is damped more than zeta, between them less (at most
zeta * 2 sqrt(w_a w_b)/(w_a + w_b) at sqrt(w_a w_b)). With f_a = n0 and f_b = max(30 Hz, 9 n0)
(the third vertical mode of an Euler-Bernoulli span, the upper limit of EN 1990 A2.4.4.2.1's
frequency range) every mode that matters for deck acceleration has at most zeta, which is the
conservative side.
"""
from __future__ import annotations

import math


def rayleigh_coefficients(zeta: float, f_a: float, f_b: float) -> tuple[float, float]:
    """(alpha [s-1], beta [s]) giving damping ratio zeta at f_a and f_b [Hz]."""
    if zeta == 0.0:
        return 0.0, 0.0
    wa, wb = 2 * math.pi * f_a, 2 * math.pi * f_b
    return 2 * zeta * wa * wb / (wa + wb), 2 * zeta / (wa + wb)


def modal_damping_ratio(f, alpha: float, beta: float):
    """Damping ratio of a mode of frequency f [Hz] under Rayleigh damping (alpha, beta)."""
    w = 2 * math.pi * f
    return alpha / (2 * w) + beta * w / 2


def upper_anchor_frequency(n0: float, requested: float = 0.0) -> float:
    """Second Rayleigh anchor [Hz]: the requested value, or max(30 Hz, 9 n0) when 0."""
    return requested if requested > 0 else max(30.0, 9.0 * n0)
