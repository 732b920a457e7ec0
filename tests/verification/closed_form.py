"""Independent closed-form and modal reference solutions used by the verification tests.

Written here from the textbook formulas; nothing in bridgetrain is imported.
"""
from __future__ import annotations

import math

import numpy as np


def eb_frequency(j: int, L: float, EI: float, mu: float) -> float:
    """Simply supported Euler-Bernoulli beam, bending mode j [Hz]: j^2 pi/(2 L^2) sqrt(EI/mu)."""
    return j * j * math.pi / (2 * L * L) * math.sqrt(EI / mu)


def _sdof_from_rest(omega, Omega, t):
    """q(t) of q'' + omega^2 q = sin(Omega t), q(0) = q'(0) = 0, and q'(t) (undamped)."""
    if abs(Omega - omega) < 1e-9 * omega:  # resonance limit
        q = (np.sin(omega * t) - omega * t * np.cos(omega * t)) / (2 * omega ** 2)
        qd = t * np.sin(omega * t) / 2
        return q, qd
    a = 1.0 / (omega ** 2 - Omega ** 2)
    q = a * (np.sin(Omega * t) - Omega / omega * np.sin(omega * t))
    qd = a * Omega * (np.cos(Omega * t) - np.cos(omega * t))
    return q, qd


def _crossing_then_free(omega, Omega, t, T):
    """q(t) of a mode under sin(Omega t) during the crossing (t <= T), then free vibration from
    the state it had at T (undamped)."""
    q, _ = _sdof_from_rest(omega, Omega, np.minimum(t, T))
    qT, qdT = _sdof_from_rest(omega, Omega, np.array(T))
    tau = t - T
    return np.where(t <= T, q, qT * np.cos(omega * tau) + qdT / omega * np.sin(omega * tau))


def fryba_midspan_deflection(t, P, c, L, EI, mu, n_modes=50):
    """Midspan deflection [m], positive downward, of an undamped simply supported beam under a
    constant force P [N] crossing at speed c [m/s] (Fryba 1972, Vibration of solids and structures
    under moving loads, ch. 1, series solution), continued as free vibration after the force left.
    """
    t = np.asarray(t, dtype=float)
    T = L / c
    out = np.zeros_like(t)
    for j in range(1, n_modes + 1):
        w = (j * math.pi / L) ** 2 * math.sqrt(EI / mu)
        W = j * math.pi * c / L
        amp = 2 * P / (mu * L)
        out += amp * _crossing_then_free(w, W, t, T) * math.sin(j * math.pi / 2)
    return out


def modal_moving_forces(t, x_axles_fn, loads, L, EI, mu, zetas, n_modes, x_out):
    """Modal solution of a simply supported beam under moving forces (independent check).

    Mode j: q_j'' + 2 zeta_j w_j q_j' + w_j^2 q_j = (2/(mu L)) sum_k P_k sin(j pi x_k(t)/L) for
    axles on the span, integrated with scipy's DOP853 at tight tolerances. Returns the
    displacement and acceleration (positive downward) at x_out.
    """
    from scipy.integrate import solve_ivp

    w = np.array([(j * math.pi / L) ** 2 * math.sqrt(EI / mu) for j in range(1, n_modes + 1)])
    jj = np.arange(1, n_modes + 1)
    z = np.asarray(zetas)[:n_modes]

    def force(tt):
        x = x_axles_fn(tt)
        on = (x >= 0) & (x <= L)
        return (2 / (mu * L)) * (np.sin(np.outer(jj, x[on]) * math.pi / L) @ loads[on])

    def rhs(tt, y):
        q, qd = y[:n_modes], y[n_modes:]
        return np.concatenate([qd, force(tt) - 2 * z * w * qd - w ** 2 * q])

    sol = solve_ivp(rhs, (t[0], t[-1]), np.zeros(2 * n_modes), t_eval=t, method="DOP853",
                    rtol=1e-9, atol=1e-14, max_step=(t[1] - t[0]))
    q, qd = sol.y[:n_modes], sol.y[n_modes:]
    qdd = np.array([force(tt) for tt in t]).T - 2 * z[:, None] * w[:, None] * qd - (w ** 2)[:, None] * q
    phi = np.sin(jj * math.pi * x_out / L)
    return phi @ q, phi @ qdd


def fryba_midspan_moment(t, P, c, L, EI, mu, n_modes=400):
    """Midspan bending moment [N m], sagging positive, of the same beam and force as
    fryba_midspan_deflection: M = -EI w'' = EI sum_j (j pi/L)^2 q_j(t) sin(j pi/2) (the series
    converges like 1/j^2: 400 modes leave ~0.1 % of PL/4)."""
    t = np.asarray(t, dtype=float)
    T = L / c
    out = np.zeros_like(t)
    for j in range(1, n_modes + 1, 2):        # even modes vanish at midspan
        k = j * math.pi / L
        w = k * k * math.sqrt(EI / mu)
        W = j * math.pi * c / L
        amp = 2 * P / (mu * L)
        out += EI * k * k * amp * _crossing_then_free(w, W, t, T) * math.sin(j * math.pi / 2)
    return out
