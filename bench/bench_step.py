"""Benchmark (issue 13, goal 1): the time-step study behind the multibody default step. Each
case a default step must serve (smooth and irregular track, a rail step, linear and every
nonlinear element, braking, a locomotive, empty wagons, the sprung mass, the single wheelset)
runs at its default step h (toolbox/solver_settings.default_time_step: 1.5 ms for freight trains on a
smooth track, 1 ms otherwise) and at h/2 in the same process, one core; printed: the summary
values that govern a bridge check and a running-safety check (EN deck acceleration, max
deflection, max M_y, max wheel unloading dQ/Q, max Y/Q) at both steps, their differences (goal:
within 2 % of the run at half the step) and the wall time of each run.

Run:  python bench/bench_step.py [--step H] [--quick]   (--step: H for every case instead of its
      default; --quick: the first two cases)
"""
from __future__ import annotations

import sys
import time

import numpy as np

import bridgetrain as bt

NONLINEAR = {"friction": True, "clearances": True, "wheel_profile": "S1002"}
KEYS = ("max_acceleration_en1990", "max_deflection", "max_moment", "max_wheel_unloading", "max_Y_over_Q",
        "wedge_slip_share")
R1 = {"train": {"kind": "freight", "wagons": 10}, "motion": {"speed": "80 km/h"}}

CASES = {
    "R1 linear": R1,
    "R1 nonlinear": {**R1, "nonlinear": NONLINEAR},
    "R1 nonlinear ERRI-low": {**R1, "nonlinear": NONLINEAR,
                              "track": {"irregularity": "ERRI-low", "irregularity_seed": 1}},
    "3 wagons braking nonlinear": {"train": {"kind": "freight", "wagons": 3},
                                   "motion": {"speed": "60 km/h", "driving": "forces"},
                                   "braking": {"enabled": True, "start_position": -20.0}, "nonlinear": NONLINEAR,
                                   "solver": {"end_time": 3.0}},
    "2ES6 + 5 wagons linear": {"train": {"kind": "freight", "wagons": 5, "locomotive": "2ES6"},
                               "motion": {"speed": "80 km/h"}},
    "10 empty wagons nonlinear": {"train": {"kind": "freight", "wagons": 10, "wagon": "12-132-empty"},
                                  "motion": {"speed": "80 km/h"}, "nonlinear": NONLINEAR},
    "1 wagon, 2 mm rail step": {"train": {"kind": "freight", "wagons": 1}, "motion": {"speed": "60 km/h"},
                                "track": {"profile_x": [0.0, 10.0, 10.5, 40.0], "profile_z": [0.0, 0.0, -0.002, -0.002]}},
    "sprung mass, VBI-25": {"bridge": {"preset": "benchmark-vbi-25"}, "train": {"kind": "sprung-mass"},
                            "motion": {"speed": 25.0}},
    "wheelset S1002, 3 mm shift": {"train": {"kind": "wheelset", "initial_lateral_shift": 0.003},
                                   "nonlinear": {"wheel_profile": "S1002"}, "motion": {"speed": "40 km/h"},
                                   "solver": {"end_time": 1.0}},
}


def default_step(raw: dict) -> float:
    return bt.Case.from_dict(raw).solver.time_step


def run(raw: dict, h: float) -> dict:
    raw = {**raw, "solver": {**raw.get("solver", {}), "time_step": h}}
    t0 = time.perf_counter()
    r = bt.run(bt.Case.from_dict(raw))
    wall = time.perf_counter() - t0
    if not r.ok:
        raise SystemExit(f"h = {h:g} s: {r.message}")
    return {**{k: float(r.summary.get(k, np.nan)) for k in KEYS}, "wall": wall}


def main() -> None:
    fixed = float(sys.argv[sys.argv.index("--step") + 1]) if "--step" in sys.argv else None
    names = list(CASES)[:2] if "--quick" in sys.argv else list(CASES)
    worst = 0.0
    for name in names:
        h = fixed or default_step(CASES[name])
        a, b = run(CASES[name], h), run(CASES[name], 0.5 * h)
        parts = []
        for k in KEYS:
            if np.isfinite(a[k]) and np.isfinite(b[k]) and abs(b[k]) > 1e-6:   # not a round-off value (linear Y/Q)
                d = a[k] / b[k] - 1.0
                worst = max(worst, abs(d))
                parts.append(f"{k} {a[k]:.5g} / {b[k]:.5g} ({d:+.2%})")
        print(f"{name}: h {h:g} s / {0.5 * h:g} s: " + ", ".join(parts)
              + f"; wall {a['wall']:.1f} s / {b['wall']:.1f} s", flush=True)
    print(f"largest difference {worst:.2%} (goal 2 %)")


if __name__ == "__main__":
    main()
