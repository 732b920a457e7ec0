"""Moving axle forces (models/moving_loads.py) and the nominal train motion outputs."""
from __future__ import annotations

import numpy as np

from bridgetrain.catalogue import series
from bridgetrain.components.base import Component, Context
from bridgetrain.declarations.components import moving_forces as _declared  # noqa: F401 (this module's outputs and metrics)
from bridgetrain.models.moving_loads import segment_loads


class TrainMotion(Component):
    """The train's nominal motion (speed profile) and its axles: train/position, train/speed,
    train/axle_positions, train/axle_loads (a force-driven train overwrites position and speed)."""

    name = "train_motion"

    def __init__(self, case):
        self.case = case

    def outputs(self, system, t, earlier: dict) -> dict:
        case = self.case
        return {"train/position": series("train/position", case.motion.position(t)),
                "train/speed": series("train/speed", case.motion.velocity(t)),
                "train/axle_positions": series("train/axle_positions", case.axle_positions),
                "train/axle_loads": series("train/axle_loads", case.axle_loads)}

    def summary(self, ds) -> dict:
        """max_coupler_force [N]: largest |coupler tension or compression| (NaN without couplers)."""
        c = ds.get("train/couplers/force")
        return {"max_coupler_force": float(np.abs(c.data).max()) if c is not None and c.data.size else np.nan}


class MovingForces(Component):
    """Axle forces at the end-of-step time t (Exudyn passes the end of the step to the pre-step
    function, so loads are consistent with the implicit step), one vectorised call per step,
    through the span-load accumulator. Loaded from the start of the dynamic run (present when
    the initial accelerations are computed)."""

    name = "moving_forces"

    def __init__(self, case):
        self.motion = case.motion
        self.offsets, self.loads = case.axle_positions, case.axle_loads

    def build(self, system, ctx: Context) -> None:
        self.span = ctx["span"]
        self.e = self.span.params.track_eccentricity

    def loads_at(self, t: float):
        """(forces (N, 3) [N], moments (N, 3) [N m]) at the segment reference points at time t."""
        x = self.motion.position(t) - self.offsets
        return segment_loads(x, self.loads, self.span.geometry, self.e)

    def start(self, system) -> None:
        self.update(system, None, t=0.0)
        self.span.loads.flush(system)

    def update(self, system, step, t: float | None = None) -> None:
        f, m = self.loads_at(step.t if t is None else t)
        self.span.loads.add_segment_loads(f, m)
