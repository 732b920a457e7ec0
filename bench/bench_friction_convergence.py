"""Benchmark (issue 25): does the answer with dry friction converge? R1 (10 loaded 12-132 wagons,
33.6 m span, 80 km/h, smooth rail) with every nonlinear element (friction wedges, centre plate,
side bearers, axle-box crowns, clearances, S1002 profile) and the sliding bearings' friction, the
bearings in their real plane (bridge.bearing_height of the span file's comment, 1.8 m): EN deck
acceleration, peak longitudinal bearing force, Delta Q/Q, max M_y at (h, N = 21), (h/2, N = 21)
and (h, N = 41), h the default step; the changes against (h, 21) the issue asks within 5 %.

Run:  python bench/bench_friction_convergence.py [--wagons N] [--set key=value ...]
          [--wagon-set name=value ...] [--quick]
      (--set: case keys; --wagon-set: a value of the wagon file's [nonlinear] table, e.g.
      wedge_sticking_stiffness=1e9, patched in this process; --quick: 2 wagons; --lagged: the
      friction limits from the state at the start of each step, the baseline before issue 25;
      --exudyn-stops: Exudyn's own stick switch at the stop of a sliding element, the baseline
      before toolbox/system.py's stop events)
"""
from __future__ import annotations

import argparse
import time

import numpy as np

import bridgetrain as bt

NONLINEAR = {"friction": True, "clearances": True, "wheel_profile": "S1002"}


def _value(text: str):
    try:
        return float(text)
    except ValueError:
        return text


def patch_wagon(values: dict) -> None:
    """Replace values of the wagon presets' [nonlinear] tables in this process."""
    if not values:
        return
    import copy

    from bridgetrain.models import presets
    original = presets.wagon_preset

    def patched(name):
        data = copy.deepcopy(original(name))
        data.setdefault("nonlinear", {}).update(values)
        return data
    presets.wagon_preset = patched


def run(wagons: int, segments: int, step_factor: float, extra: dict) -> dict:
    raw = {"train": {"kind": "freight", "wagons": wagons}, "motion": {"speed": "80 km/h"},
           "track": {"rail_line": "smooth"}, "bridge": {"segments": segments, "bearing_height": 1.8},
           "nonlinear": dict(NONLINEAR)}
    for key, value in extra.items():
        section, name = key.split(".", 1)
        raw.setdefault(section, {})[name] = _value(value)
    case = bt.Case.from_dict(raw)
    h = case.solver.time_step * step_factor
    case = case.with_changes({"solver.time_step": h})
    t0 = time.perf_counter()
    r = bt.run(case)
    wall = time.perf_counter() - t0
    if not r.ok:
        return {"status": r.message, "h": h, "wall": wall}
    longitudinal = np.abs(np.asarray(r["bridge/supports/longitudinal_force"])).max()
    friction = np.abs(np.asarray(r["bridge/supports/friction_force"])).max() \
        if "bridge/supports/friction_force" in r.datasets else np.nan
    return {"status": "ok", "h": h, "wall": wall, "en1990": r.summary["max_acceleration_en1990"],
            "bearing_x": float(longitudinal), "friction": float(friction),
            "dQ/Q": r.summary["max_wheel_unloading"], "M_y": r.summary["max_moment"]}


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--wagons", type=int, default=10)
    parser.add_argument("--set", action="append", default=[], help="key=value, e.g. nonlinear.bearing_friction=0.03")
    parser.add_argument("--wagon-set", action="append", default=[], help="name=value of the wagon's [nonlinear]")
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--lagged", action="store_true", help="the friction limits lagged one step (the baseline)")
    parser.add_argument("--exudyn-stops", action="store_true",
                        help="Exudyn's own stick switch at a stop instead of the stop event (the baseline)")
    args = parser.parse_args()
    if args.lagged:
        from bridgetrain.components import friction_limits
        friction_limits.SAME_STEP = False
    if args.exudyn_stops:
        from bridgetrain import system
        system.FRICTION_STOPS = False
    extra = dict(item.split("=", 1) for item in args.set)
    patch_wagon({name: float(value) for name, value in (item.split("=", 1) for item in args.wagon_set)})
    wagons = 2 if args.quick else args.wagons
    cases = [("h, N=21", 21, 1.0), ("h/2, N=21", 21, 0.5), ("h, N=41", 41, 1.0)]
    rows = {}
    keys = ("en1990", "bearing_x", "friction", "dQ/Q", "M_y")
    for label, n, f in cases:
        rows[label] = row = run(wagons, n, f, extra)
        if row["status"] != "ok":
            print(f"{label:10s} h={row['h'] * 1e3:.3g} ms: {row['status']} ({row['wall']:.0f} s)", flush=True)
            continue
        print(f"{label:10s} h={row['h'] * 1e3:.3g} ms: EN acc {row['en1990']:.4g} m/s2, bearing x {row['bearing_x'] / 1e3:.4g} kN, "
              f"friction {row['friction'] / 1e3:.4g} kN, dQ/Q {row['dQ/Q']:.4g}, M_y {row['M_y'] / 1e6:.5g} MN m, "
              f"wall {row['wall']:.0f} s", flush=True)
    base = rows["h, N=21"]
    if base["status"] != "ok":
        return
    print("\nchange against (h, N=21):")
    for label in ("h/2, N=21", "h, N=41"):
        row = rows[label]
        if row["status"] == "ok":
            print(f"  {label:10s} " + ", ".join(f"{k} {row[k] / base[k] - 1:+.2%}" for k in keys))


if __name__ == "__main__":
    main()
