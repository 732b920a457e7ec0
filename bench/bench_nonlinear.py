"""Benchmark: R1 (10 loaded 12-132 wagons, 80 km/h, default span) linear vs every nonlinear
element on (friction, clearances, S1002 profile law). The issue asks the nonlinear run to stay
within 2x the linear wall time; both are measured here in the same process, one after the other.

Run:  python bench/bench_nonlinear.py
"""
from __future__ import annotations

import time

import bridgetrain as bt


def timed(cfg):
    case = bt.Case.from_dict(cfg)
    t0 = time.perf_counter()
    r = bt.run(case)
    return r, time.perf_counter() - t0


def main():
    base = {"train": {"kind": "freight", "wagons": 10}, "motion": {"speed": "80 km/h"}}
    variants = {
        "linear": {},
        "friction": {"friction": True},
        "clearances": {"clearances": True},
        "S1002": {"wheel_profile": "S1002"},
        "all": {"friction": True, "clearances": True, "wheel_profile": "S1002"},
    }
    walls = {}
    for name, nl in variants.items():
        r, wall = timed({**base, "nonlinear": nl})
        walls[name] = wall
        print(f"{name:<11} wall {wall:6.1f} s  ratio to linear {wall / walls['linear']:.2f}  "
              f"deck {r.summary['max_deflection'] * 1e3:.3f} mm  EN acc {r.summary['max_acceleration_en1990']:.3f} m/s2  "
              f"dQ/Q {r.summary['max_wheel_unloading']:.3f}  Newton/step {r.solver_stats['newton_iterations'] / r.solver_stats['steps']:.2f}")


if __name__ == "__main__":
    main()
