"""Physical constants, each defined once (SI units)."""
from __future__ import annotations

G_STANDARD = 9.80665   # m s-2, standard gravity (CGPM 1901): wagon masses to axle loads, and the
                       # default solver.gravity, so moving-force and multibody trains weigh the same
