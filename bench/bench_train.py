"""Benchmark R1: loaded 12-132 wagons over the default 33.6 m span at 80 km/h (issue 3).

Reports, on one core (one process): wall time / simulated time (from the first axle entering
to the last axle leaving), Newton iterations per step, Jacobian updates, and the scaling with
the number of wagons (1, 5, 10, 20); and an accuracy study of the time step: deck peak
deflection, EN 1990 deck acceleration and wheel unloading at h, h/2, h/4 (3 wagons), errors
against the h/4 run. Baseline in the same run: the moving-force model of the same train.

Run:  python bench/bench_train.py [--quick]
"""
from __future__ import annotations

import argparse
import time

import bridgetrain as bt


def crossing(wagons: int, h: float | None = None):
    cfg = {"train": {"kind": "freight", "wagons": wagons}, "motion": {"speed": "80 km/h"},
           "solver": {"after_time": 0.0}}
    if h:
        cfg["solver"]["time_step"] = h
    case = bt.Case.from_dict(cfg)
    t0 = time.perf_counter()
    r = bt.run(case)
    return case, r, time.perf_counter() - t0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="1 and 5 wagons only, no accuracy study")
    args = ap.parse_args()
    print(f"{'wagons':>6} {'h [s]':>7} {'sim [s]':>8} {'wall [s]':>9} {'wall/sim':>9} {'Newton/step':>12} {'Jac upd':>8} "
          f"{'moving-force wall [s]':>22} {'ratio':>6}")
    for n in ((1, 5) if args.quick else (1, 5, 10, 20)):
        case, r, wall = crossing(n)
        mf = bt.Case.from_dict({"train": {"kind": "moving-forces", "wagons": n}, "motion": {"speed": "80 km/h"},
                                "solver": {"after_time": 0.0}})
        t0 = time.perf_counter()
        bt.run(mf)
        wall_mf = time.perf_counter() - t0
        st = r.solver_stats
        print(f"{n:>6} {case.solver.time_step:>7.0e} {case.end_time():>8.2f} {wall:>9.2f} {wall / case.end_time():>9.2f} "
              f"{st['newton_iterations'] / st['steps']:>12.2f} {st['jacobian_updates']:>8d} {wall_mf:>22.2f} {wall / wall_mf:>6.1f}")
    if args.quick:
        return
    print("\naccuracy of the time step (3 wagons): value, error vs h = 2.5e-4")
    runs = {h: crossing(3, h)[1].summary for h in (1e-3, 5e-4, 2.5e-4)}
    ref = runs[2.5e-4]
    for key in ("max_deflection", "max_acceleration_en1990", "max_wheel_unloading"):
        cells = "  ".join(f"h={h:.1e}: {runs[h][key]:.5g} ({runs[h][key] / ref[key] - 1:+.2%})" for h in (1e-3, 5e-4))
        print(f"  {key:<26} {cells}  h=2.5e-4: {ref[key]:.5g}")


if __name__ == "__main__":
    main()
