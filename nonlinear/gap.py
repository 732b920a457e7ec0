"""Clearance (gap) element: no force inside the clearance, a stiff, optionally damped stop outside.

For the relative coordinate s (models: side bearer vertical clearance, axle box - side frame
longitudinal and lateral gaps, coupler slack), with clearance [lower, upper]:

    F = -k_stop (s - upper) - c_stop s'   for s > upper
    F = -k_stop (s - lower) - c_stop s'   for s < lower
    F = 0                                  inside

plus an optional linear spring k (s - offset) acting everywhere (e.g. a draft gear behind the
coupler slack). Exudyn's limit stops in ObjectConnectorCoordinateSpringDamperExt implement it
(active-set switching in the discontinuous iteration, no smoothing).
"""
from __future__ import annotations

from dataclasses import dataclass

from bridgetrain.errors import ParameterError


@dataclass(frozen=True)
class GapSpec:
    """Clearance bounds lower <= upper [m], stop stiffness [N/m], stop damping [N s/m], and an
    optional spring [N/m] in parallel."""

    lower: float
    upper: float
    stop_stiffness: float
    stop_damping: float = 0.0
    spring: float = 0.0

    def __post_init__(self):
        if not self.lower <= self.upper:
            raise ParameterError("gap.lower", self.lower, f"<= gap.upper = {self.upper}")
        if self.stop_stiffness <= 0:
            raise ParameterError("gap.stop_stiffness", self.stop_stiffness, "a number > 0")

    def force(self, s: float, v: float = 0.0) -> float:
        """Force [N] on body 1 at relative coordinate s [m] and rate v [m/s] (reference law)."""
        f = -self.spring * s
        if s > self.upper:
            f += -self.stop_stiffness * (s - self.upper) - self.stop_damping * v
        elif s < self.lower:
            f += -self.stop_stiffness * (s - self.lower) - self.stop_damping * v
        return f


def add_gap(system, body0: int, body1: int, local0, local1, axis, spec: GapSpec):
    """Add a gap element between two body points along ``axis`` (body 0 axes) to a system."""
    return system.add_coordinate_element(body0, body1, local0, local1, axis, spring=spec.spring,
                                         stops=(spec.lower, spec.upper, spec.stop_stiffness, spec.stop_damping))
