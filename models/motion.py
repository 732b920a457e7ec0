"""Longitudinal motion of the train: constant speed or constant acceleration/deceleration."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class SpeedProfile:
    """Position of the first axle s(t) = s0 + v0 t + a t^2 / 2 [m], speed v(t) = v0 + a t [m/s].

    A braking train (a < 0) stops at t_stop = -v0/a and stays there (no reversing).

    Parameters
    ----------
    speed : float
        Initial speed v0 [m s-1], > 0.
    acceleration : float
        Constant acceleration a [m s-2], negative = braking.
    start_position : float
        x of the first axle at t = 0 [m] (0 = entering the span).
    """

    speed: float
    acceleration: float = 0.0
    start_position: float = 0.0

    @property
    def stop_time(self) -> float:
        """Time [s] at which a braking train stands still (inf if it never stops)."""
        return -self.speed / self.acceleration if self.acceleration < 0 else np.inf

    def velocity(self, t):
        """Speed [m s-1] at time(s) t [s]."""
        t = np.minimum(np.asarray(t, dtype=float), self.stop_time)
        return self.speed + self.acceleration * t

    def position(self, t):
        """x of the first axle [m] at time(s) t [s]."""
        t = np.minimum(np.asarray(t, dtype=float), self.stop_time)
        return self.start_position + self.speed * t + 0.5 * self.acceleration * t * t

    def time_to_reach(self, x: float) -> float:
        """First time [s] at which the first axle is at x [m] (inf if it stops before)."""
        dx = x - self.start_position
        if dx <= 0:
            return 0.0
        a, v = self.acceleration, self.speed
        if abs(a) < 1e-12:
            return dx / v
        disc = v * v + 2 * a * dx
        if disc < 0:
            return np.inf
        return (-v + np.sqrt(disc)) / a
