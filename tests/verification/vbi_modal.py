"""Independent coupled modal solution of a sprung mass crossing a simply supported beam.

Formulation of Cantero's VBI-2D analytical verification (beam modes phi_i = sqrt(2/L)
sin(i pi x/L), sprung mass on a spring-damper kV, cV riding on the beam with road profile h(x),
constant acceleration, Newmark average acceleration, 100 modes, dt = 1e-3 s), written here from
the equations of motion:
    mV yv'' + cV (yv' - yb' - h') + kV (yv - yb - h) = 0
    mB qi'' + mB wi^2 qi = phi_i(x) [mV g - kV (yv - yb - h) - cV (yv' - yb' - h')]   (g < 0)
with yb = sum_i phi_i(x) qi and yb' = sum_i phi_i qi' + v phi_i'(x) qi (moving point).
"""
from __future__ import annotations

import numpy as np


def sprung_mass_crossing(L, EI, mB, mV, kV, cV, v0, acc, ramp=None, n_modes=100, dt=1e-3, g=-9.81):
    """Times [s] and midspan deflection [m] (up positive) while the mass is on the beam."""
    T = L / v0 if acc == 0 else (np.sqrt(v0 ** 2 + 2 * acc * L) - v0) / acc
    t = np.arange(0.0, T + 1e-12, dt)
    x = v0 * t + 0.5 * acc * t ** 2
    v = v0 + acc * t
    h = np.zeros_like(t) if ramp is None else np.interp(x, *ramp)
    hd = np.concatenate([[0.0], np.diff(h)]) / dt
    i = np.arange(1, n_modes + 1)
    wB = (i * np.pi / L) ** 2 * np.sqrt(EI / mB)
    phi = lambda xx: np.sqrt(2 / L) * np.sin(i * np.pi * xx / L) * (0 <= xx <= L)  # noqa: E731
    dphi = lambda xx: np.sqrt(2 / L) * (i * np.pi / L) * np.cos(i * np.pi * xx / L) * (0 <= xx <= L)  # noqa: E731
    n = n_modes + 1
    M = np.diag(np.concatenate([[mV], np.full(n_modes, mB)]))
    Q, Qd, Qdd = np.zeros((n, t.size)), np.zeros((n, t.size)), np.zeros((n, t.size))
    b, d = 0.25, 0.5
    c1, c2, c3, c4, c5, c6 = 1 / (b * dt ** 2), d / (b * dt), 1 / (b * dt), 1 / (2 * b) - 1, 1 - d / b, (1 - d / (2 * b)) * dt
    for k in range(t.size - 1):
        p, dp = phi(x[k]), dphi(x[k])
        K = np.zeros((n, n))
        C = np.zeros((n, n))
        # vehicle row: kV yv - kV p.q - cV v dp.q ; beam rows: + kV p p^T q + cV v p dp^T q - kV p yv
        K[0, 0] = kV
        K[0, 1:] = -kV * p - cV * v[k] * dp
        K[1:, 0] = -kV * p
        K[1:, 1:] = np.diag(mB * wB ** 2) + kV * np.outer(p, p) + cV * v[k] * np.outer(p, dp)
        C[0, 0] = cV
        C[0, 1:] = -cV * p
        C[1:, 0] = -cV * p
        C[1:, 1:] = cV * np.outer(p, p)
        p1 = phi(x[k + 1])
        F = np.concatenate([[kV * h[k + 1] + cV * hd[k + 1]], (mV * g - kV * h[k + 1] - cV * hd[k + 1]) * p1])
        Keff = K + c1 * M + c2 * C
        A = Q[:, k] * c1 + Qd[:, k] * c3 + Qdd[:, k] * c4
        B = c2 * Q[:, k] - c5 * Qd[:, k] - c6 * Qdd[:, k]
        Q[:, k + 1] = np.linalg.solve(Keff, F + M @ A + C @ B)
        Qd[:, k + 1] = c2 * Q[:, k + 1] - B
        Qdd[:, k + 1] = Q[:, k + 1] * c1 - A
    return t, phi(L / 2) @ Q[1:, :]
