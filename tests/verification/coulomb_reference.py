"""Forced Coulomb oscillator: Den Hartog's exact steady state and an event-based exact integration.

System: mass m on a linear spring k, harmonic force F0 cos(w t), dry friction of constant
magnitude Ff, no viscous damping:

    m x'' + k x + Ff sign(x') = F0 cos(w t),   sticking (x' = 0) while |F0 cos(w t) - k x| <= Ff.

Source: J. P. Den Hartog, "Forced vibrations with combined Coulomb and viscous friction",
Trans. ASME APM-53-9 (1931) 107-115 (the Coulomb-only part, also in Phil. Mag. S. 7, vol. 9
(1930) 801-817, and Den Hartog, Mechanical Vibrations, 4th ed. 1956, sec. 8.x).
The formulas below are re-derived here (not copied), and checked against ``simulate``.

Notation: wn = sqrt(k/m), beta = w/wn, r = Ff/F0, x_st = F0/k, theta = pi/beta (the half
forcing period pi/w in units of 1/wn).

Continuous motion ("two stops per cycle", symmetric): measure t from the stop at x = +X and
write the force there as F0 cos(w t + phi). While the mass moves back (x' < 0, friction +Ff),

    x(t) = A cos(wn t) + B sin(wn t) + Ff/k + x_st V0 cos(w t + phi),   V0 = 1/(1 - beta^2).

Periodicity (x(0) = X, x'(0) = 0, x(pi/w) = -X, x'(pi/w) = 0) gives A = -Ff/k,
B = -(Ff/k) sin(theta)/(1 + cos(theta)), and

    x_st V0 cos(phi) = X,   x_st V0 sin(phi) = -(Ff/k) U,   U = sin(theta) / (beta (1 + cos(theta))),

hence Den Hartog's amplitude

    X / x_st = sqrt(V0^2 - r^2 U^2).

Stop condition (the boundary of continuous motion): at the stop the spring force minus the
applied force, k X - F0 cos(phi) = k X (1 - 1/V0) = k X beta^2, must exceed the friction limit,
otherwise the mass sticks: beta^2 X / x_st > r, i.e.

    r < r_b(beta) = |V0| / sqrt(U^2 + 1/beta^4).

(At beta = 1/(2n+1), 1 + cos(theta) = 0 and r_b = 0: no continuous motion; at beta = 1 the
amplitude is unbounded for r < pi/4 and r_b -> pi/4. At beta = 1/(2n), U = 0 and the free
vibration fits a half forcing period: a mean offset of the motion is not restored by the
stops, so from rest the motion is asymmetric and sticks for many periods (beta 0.5, r 0.2:
still 0.03 T of sticking per period after 28 periods); avoid these beta.) ``half_cycle_reverses`` checks in
addition that x' keeps its sign between the stops, which the stop condition alone does not
guarantee at low beta.

Stability: at a stop the acceleration jumps from -(k X beta^2 + Ff)/m to -(k X beta^2 - Ff)/m,
so a velocity perturbation is scaled by q = (beta^2 X/x_st - r) / (beta^2 X/x_st + r) < 1 at
each stop: the periodic motion attracts, fastest near the boundary (``contraction``).

``simulate`` integrates the piecewise-linear equation exactly: scipy's solve_ivp (DOP853,
tight tolerances) in each sliding phase, ended by an event at x' = 0, where the mass reverses
(|F0 cos(w t) - k x| > Ff, sliding on in the direction of that force) or sticks; a sticking
phase ends at the first time |F0 cos(w t) - k x| reaches Ff with the force leaving the band,
found in closed form (arccos). Nothing from bridgetrain is used here.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import solve_ivp


# --- closed form ----------------------------------------------------------------------
def v0(beta: float) -> float:
    """Undamped magnification V0 = 1/(1 - beta^2) (negative above resonance)."""
    return 1.0 / (1.0 - beta * beta)


def u_factor(beta: float) -> float:
    """Den Hartog's U = sin(pi/beta) / (beta (1 + cos(pi/beta)))."""
    th = math.pi / beta
    return math.sin(th) / (beta * (1.0 + math.cos(th)))


def amplitude(beta: float, r: float) -> float:
    """Den Hartog's steady-state amplitude X / (F0/k) of continuous motion (nan where the
    expression has no real value)."""
    a = v0(beta) ** 2 - (r * u_factor(beta)) ** 2
    return math.sqrt(a) if a >= 0 else math.nan


def phase(beta: float, r: float) -> float:
    """Forcing phase w t (mod 2 pi) at which the mass stops at x = +X: the angle phi with
    V0 cos(phi) = X/x_st, V0 sin(phi) = -r U."""
    return math.atan2(-r * u_factor(beta) / v0(beta), amplitude(beta, r) / v0(beta)) % (2 * math.pi)


def boundary(beta: float) -> float:
    """Largest r = Ff/F0 of continuous (non-sticking) motion: |V0| / sqrt(U^2 + 1/beta^4)."""
    return abs(v0(beta)) / math.sqrt(u_factor(beta) ** 2 + beta ** -4)


def contraction(beta: float, r: float) -> float:
    """Factor on a velocity perturbation at each stop, (beta^2 X - r)/(beta^2 X + r) (X in x_st)."""
    s = beta * beta * amplitude(beta, r)
    return (s - r) / (s + r)


def half_cycle(beta: float, r: float, tau):
    """Den Hartog's closed-form x/x_st and x'/(x_st wn) at times wn t = tau in [0, pi/beta]
    after the stop at +X (the other half cycle is its mirror image)."""
    tau = np.asarray(tau, dtype=float)
    V, phi = v0(beta), phase(beta, r)
    b = -r * math.sin(math.pi / beta) / (1.0 + math.cos(math.pi / beta))
    x = -r * np.cos(tau) + b * np.sin(tau) + r + V * np.cos(beta * tau + phi)
    v = r * np.sin(tau) + b * np.cos(tau) - V * beta * np.sin(beta * tau + phi)
    return x, v


def half_cycle_reverses(beta: float, r: float, n: int = 2001) -> bool:
    """True if the closed-form half cycle keeps x' < 0 strictly between the two stops (one
    reversal per half period, as Den Hartog assumes)."""
    tau = np.linspace(0.0, math.pi / beta, n)[1:-1]
    return bool(np.all(half_cycle(beta, r, tau)[1] < 0.0))


def continuous_motion(beta: float, r: float) -> bool:
    """Den Hartog's solution holds: below the stick boundary and x' of one sign per half cycle."""
    return r < boundary(beta) and half_cycle_reverses(beta, r)


# --- event-based exact integration ------------------------------------------------------
@dataclass
class Run:
    """Result of ``simulate``: dense samples (t, x, v), the stops (t, x) where x' = 0 and the
    sticking intervals (start, end)."""

    t: np.ndarray
    x: np.ndarray
    v: np.ndarray
    stops: list = field(default_factory=list)
    sticks: list = field(default_factory=list)
    period: float = 0.0

    def amplitude(self, periods: int = 1) -> float:
        """(max x - min x)/2 over the last ``periods`` forcing periods (from the stops: they are
        the extremes, located by the events)."""
        t_end = self.t[-1]
        xs = [x for (t, x) in self.stops if t >= t_end - periods * self.period]
        return 0.5 * (max(xs) - min(xs))

    def amplitude_per_period(self) -> np.ndarray:
        """Half the peak-to-peak stop positions in each whole forcing period."""
        n = int(math.floor(self.t[-1] / self.period + 1e-9))
        ts = np.array([s[0] for s in self.stops])
        xs = np.array([s[1] for s in self.stops])
        out = []
        for j in range(n):
            sel = (ts >= j * self.period) & (ts < (j + 1) * self.period)
            out.append(0.5 * (xs[sel].max() - xs[sel].min()) if sel.any() else math.nan)
        return np.array(out)

    def stick_time(self, t_from: float) -> float:
        """Total sticking time after ``t_from``."""
        return sum(max(0.0, b - max(a, t_from)) for a, b in self.sticks if b > t_from)


def _stick_end(ts, xs, m, k, F0, Ff, w):
    """First time after ts at which the force F0 cos(w t) - k xs leaves the band [-Ff, Ff]
    (None: it never does)."""
    T = 2 * math.pi / w
    best = None
    for level, leaving in ((Ff, +1.0), (-Ff, -1.0)):
        c = (k * xs + level) / F0
        if abs(c) > 1.0:
            continue
        a = math.acos(c)
        for base in (a, -a):   # w t = +-acos(c) + 2 pi n
            n0 = math.floor((w * ts - base) / (2 * math.pi))
            for n in range(n0, n0 + 3):
                t = (base + 2 * math.pi * n) / w
                if t <= ts + 1e-12 * T:
                    continue
                dfdt = -F0 * w * math.sin(w * t)
                if dfdt * leaving > 0 and (best is None or t < best):
                    best = t
    return best


def simulate(beta: float, r: float, periods: float, *, m: float = 1.0, k: float = 1.0, F0: float = 1.0,
             x0: float = 0.0, v0_: float = 0.0, t0: float = 0.0, samples_per_period: int = 200,
             rtol: float = 1e-12, atol: float = 1e-14) -> Run:
    """Exact integration of m x'' + k x + Ff sign(x') = F0 cos(w t), Ff = r F0, w = beta wn,
    from (x0, v0_) at t0 over ``periods`` forcing periods (see the module docstring)."""
    wn = math.sqrt(k / m)
    w = beta * wn
    Ff = r * F0
    T = 2 * math.pi / w
    t_end = t0 + periods * T
    dt_out = T / samples_per_period
    ts, xs, vs = [np.array([t0])], [np.array([x0])], [np.array([v0_])]
    stops, sticks = [], []
    t, x, v = t0, x0, v0_

    def force(tt, xx):
        return F0 * math.cos(w * tt) - k * xx

    while t < t_end - 1e-12 * T:
        if v == 0.0:
            f = force(t, x)
            if abs(f) <= Ff:   # stick until the force leaves the band
                te = _stick_end(t, x, m, k, F0, Ff, w)
                te = t_end if te is None else min(te, t_end)
                sticks.append((t, te))
                tt = np.arange(t, te, dt_out)[1:]
                ts.append(np.r_[tt, te])
                xs.append(np.full(tt.size + 1, x))
                vs.append(np.zeros(tt.size + 1))
                t = te
                if t >= t_end - 1e-12 * T:
                    break
                f = force(t, x)
            s = 1.0 if f > 0 else -1.0
        else:
            s = 1.0 if v > 0 else -1.0

        def rhs(tt, y, s=s):
            return [y[1], (F0 * math.cos(w * tt) - k * y[0] - s * Ff) / m]

        def reversal(tt, y, s=s):
            return s * y[1]
        reversal.terminal, reversal.direction = True, -1

        t_eval = np.arange(t, t_end, dt_out)[1:]
        sol = solve_ivp(rhs, (t, t_end), [x, v], method="DOP853", rtol=rtol, atol=atol, events=reversal,
                        t_eval=t_eval, dense_output=False)
        ts.append(sol.t)
        xs.append(sol.y[0])
        vs.append(sol.y[1])
        if sol.status == 1:   # x' = 0
            t, x, v = float(sol.t_events[0][0]), float(sol.y_events[0][0][0]), 0.0
            stops.append((t, x))
            ts.append(np.array([t]))
            xs.append(np.array([x]))
            vs.append(np.array([0.0]))
        else:
            t, x, v = float(sol.t[-1]) if sol.t.size else t_end, float(sol.y[0][-1]), float(sol.y[1][-1])
            break
    t_all, x_all, v_all = np.concatenate(ts), np.concatenate(xs), np.concatenate(vs)
    order = np.argsort(t_all, kind="stable")
    return Run(t_all[order], x_all[order], v_all[order], stops, sticks, T)
