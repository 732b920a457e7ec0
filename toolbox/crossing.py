"""Whether a run's train crossed the whole span: the dynamic ratios (DAF of deflection, moment,
shear, support shear; the EN 1991-2 design ratios) compare the run's largest response with the
same train's static maximum over *every* position on the span, so they mean something only for
a complete crossing. A run cut short (``solver.end_time`` before the last axle leaves the
girder, or a train stopping on it) or a train that never reaches the span gets NaN ratios and
says so in its ``crossing`` summary entry.
"""
from __future__ import annotations

import numpy as np

from bridgetrain.declarations.crossing import COMPLETE

CUT_SHORT = "incomplete: the last axle had not left the span when the run ended (ratios NaN)"
NEVER = "never on the span: the first axle did not reach it (ratios NaN)"


def crossing_state(case, ds: dict) -> str:
    """COMPLETE, CUT_SHORT or NEVER for the run's datasets ``ds`` (the first axle's x from the
    span start: train/position if the run has it, else the case's prescribed motion at the
    output times)."""
    t = ds["time"].data
    if t.size == 0:
        return NEVER
    x = ds["train/position"].data if "train/position" in ds else case.motion.position(t)
    x = np.asarray(x, dtype=float)
    if not np.any(x >= 0.0):
        return NEVER
    last = x[-1] - float(np.asarray(case.axle_positions, float)[-1])
    return COMPLETE if last >= case.span.length else CUT_SHORT


def complete(case, ds: dict) -> bool:
    """Whether the run's train crossed the whole span (``crossing_state`` is COMPLETE)."""
    return crossing_state(case, ds) == COMPLETE
