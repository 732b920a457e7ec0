"""Friction limits from the state they act on (issue 25): one mechanism for every dry-friction
element whose limit depends on a normal force (bearings mu N, wedges mu Q/(tan a -+ mu), centre
plate (2/3) mu N R, ...).

Per step: the pre-step predicts each limit by linear extrapolation of the last two accepted
steps' limits, L = 2 L_k - L_(k-1), and writes it; after every Newton solve of the step the
limits are evaluated again from the solved state (their rule at the normal force of that
state) and written where they changed, and the largest change of a *sliding* element (its
force is the limit) is returned as the post-Newton error [N]: above the solver's discontinuous
tolerance (1 N) the step is solved again with the new limits, so the accepted step's friction
force is mu N of that step's own normal force (fixed-point iteration, its contraction the small
sensitivity of the normal force to the friction force). A sticking element's force does not
depend on its limit; if the new limit is below its force, Exudyn's own post-Newton step of the
element switches it to sliding (called after this one) and asks for the re-solve itself.

Before: the limit was written once per step (every 2 ms for the running gear) from the state at
the start of the step, lagged; a limit coupled back to its normal force through an eccentric
bearing made the lag a feedback loop (2 wagons, bearings 1.8 m below the axis, k_stick 1e9 N/m:
EN deck acceleration 0.46 / 1.88 / 0.45 m/s2 at h = 1.5 / 0.75 / 0.375 ms).
"""
from __future__ import annotations

from collections.abc import Callable

import numpy as np

# False: the limits are written once per step from the state at its start (the lagged update
# before issue 25), kept only as the baseline of bench/bench_friction_convergence.py --lagged
SAME_STEP = True
# N (N m for a torque): a limit that moved less than this from the written one is not written
# again, 1/1000 of the solver's discontinuous tolerance (1 N: a sliding element's limit
# change below it does not re-solve a step). Measured on R1 with every nonlinear element:
# 86 % of the per-Newton rewrites changed a limit by less (most by round-off), 61 % of all
# writes; each write costs Exudyn's parameter call, ~2 us.
WRITE_TOLERANCE = 1e-3


class StepLimits:
    """The limits of ``elements`` (system CoordinateElements) computed by ``compute(system)``
    (an array [N] or [N m], one per element) from the current state, kept consistent with the
    state of the step they act in (module docstring). ``log`` holds (t [s], limits) accepted at
    the end of each step, for the outputs."""

    def __init__(self, elements: list, compute: Callable[[object], np.ndarray]):
        self.elements = list(elements)
        self.compute = compute
        self.written = np.full(len(self.elements), np.nan)   # as last written (a copy is kept per step)
        self.accepted: list[np.ndarray] = []                  # the last two steps' accepted limits
        self.log: list[tuple[float, np.ndarray]] = []

    def _write(self, system, new: np.ndarray) -> np.ndarray:
        """Write the limits that changed by more than WRITE_TOLERANCE from the written ones;
        the changes [N] from the written ones (0 where unchanged)."""
        new = np.maximum(np.asarray(new, dtype=float), 0.0)
        change = np.where(np.isnan(self.written), np.inf, np.abs(new - self.written))
        write = np.flatnonzero(change > WRITE_TOLERANCE)
        if write.size:
            system.set_friction_limits([self.elements[k] for k in write.tolist()], new[write])
            self.written[write] = new[write]
        return np.where(np.isfinite(change), change, 0.0)

    def start(self, system) -> None:
        """The limits of the initial (static) state, as the first accepted ones."""
        if not self.elements:
            return
        self._write(system, self.compute(system))
        self.accepted = [self.written.copy()]
        self.log = [(system.time(), self.written.copy())]

    def predict(self, system) -> None:
        """Pre-step: the last step's limits are accepted (logged at its end time); the new step
        starts from their linear extrapolation."""
        if not self.elements:
            return
        if not self.accepted:      # before the statics: the limits of the state as it is
            self._write(system, self.compute(system))
            return
        if system.time() > self.log[-1][0]:
            self.accepted = (self.accepted + [self.written.copy()])[-2:]
            self.log.append((system.time(), self.written.copy()))
        if not SAME_STEP:
            self._write(system, self.compute(system))
        elif len(self.accepted) == 2:
            self._write(system, 2.0 * self.accepted[1] - self.accepted[0])

    def correct(self, system) -> float:
        """Post-Newton: the limits of the solved state written; the largest change of a sliding
        element [N] (0 when none changed)."""
        if not self.elements or not SAME_STEP:
            return 0.0
        change = self._write(system, self.compute(system))
        sliding = system.friction_sliding(self.elements)
        return float(change[sliding].max()) if sliding.any() else 0.0

    def limits_at(self, t: np.ndarray) -> np.ndarray:
        """(n, n_elements) limit in force at the output times t [s] (the accepted step ending
        at or before t; NaN before the first)."""
        out = np.full((np.asarray(t).size, len(self.elements)), np.nan)
        if not self.log:
            return out
        times = np.array([time for time, _ in self.log])
        values = np.stack([v for _, v in self.log])
        k = np.searchsorted(times, np.asarray(t) + 1e-12, side="right") - 1
        ok = k >= 0
        out[ok] = values[k[ok]]
        return out
