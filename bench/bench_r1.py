"""Benchmark (issue 13, goal 1): R1 (10 loaded 12-132 wagons, 33.6 m span, 80 km/h) linear and
with every nonlinear element (friction, clearances, S1002 with spin), whole run on one core:
wall / simulated time, the share of the per-step Python updates, Newton iterations per step,
Jacobian updates, Exudyn's memory allocations per step (its InfoStat counters: the index-list
rebuilds when contact markers move to the next segment, and the rest); then the step study:
EN deck acceleration, max wheel unloading dQ/Q and max deflection at the default step against
half of it (goal: within 2 %), with the wall-time ratio of the two in the same run.

With --breakdown: R1 linear and nonlinear at the default step with Exudyn's CPU-time
statistics, each part as a multiple of real time (wall of the part / simulated time): the floor
the solver sets without any per-step Python and any output (its residual, linear solves, mass
matrix...) against goal 1's 0.6x / 1.0x.

With --modal: the same runs on the modal span (bridge.model = "modal", its default modes; the
sliding bearings' friction off in both, the modal span's bearings being linear) against the
segment span, wall times and the differences of the summary values (goal 2: within 1 %).

Run:  python bench/bench_r1.py [--quick] [--modal] [--breakdown] [--step S]
      (--quick: linear only, 2 s simulated, no step study; --step: the default step to study)
"""
from __future__ import annotations

import sys
import time

import numpy as np

import bridgetrain as bt
from bridgetrain.result import Result
from bridgetrain.simulation import Simulation
from bridgetrain.system import System

NONLINEAR = {"friction": True, "clearances": True, "wheel_profile": "S1002"}
KEYS = ("max_acceleration_en1990", "max_wheel_unloading", "max_deflection")
MODAL_KEYS = KEYS + ("max_acceleration", "max_moment", "max_shear", "max_bearing_vertical", "daf")


def allocations() -> np.ndarray:
    """Exudyn's counts of new arrays, vectors and matrices so far (what its solver's warning
    checks: the largest of their increases over a solve); subtract two of them, then max."""
    import exudyn as exu
    return np.asarray(exu.special.InfoStat(False), dtype=float)[[0, 2, 4]]


def run(nonlinear: bool, h: float | None = None, end_time: float = 0.0, model: str | None = None) -> dict:
    raw = {"train": {"kind": "freight", "wagons": 10, "wagon": "12-132-loaded"}, "motion": {"speed": "80 km/h"},
           "solver": {"end_time": end_time}}
    if nonlinear:
        raw["nonlinear"] = dict(NONLINEAR)
    if model:      # the modal span's bearings are linear: no bearing friction in either model
        raw["bridge"] = {"model": model}
        raw.setdefault("nonlinear", {})["bearing_friction"] = 0.0
    if h:
        raw["solver"]["time_step"] = h
    case = bt.Case.from_dict(raw)
    sim = Simulation(case)
    spent = {"python": 0.0, "rebuild_alloc": 0}
    pre_step, finish = sim.pre_step, System.finish_step

    def timed_pre_step(t):
        t0 = time.perf_counter()
        pre_step(t)
        spent["python"] += time.perf_counter() - t0
    sim.pre_step = timed_pre_step

    def counted_finish(self):
        a0 = allocations()
        out = finish(self)
        spent["rebuild_alloc"] += float(np.max(allocations() - a0))
        return out
    System.finish_step = counted_finish
    result = Result(name="r1", config_toml=case.toml, speed=case.speed)
    a0 = allocations()
    t0 = time.perf_counter()
    try:
        sim.run(result)
    finally:
        System.finish_step = finish
    wall = time.perf_counter() - t0
    st = result.solver_stats
    steps = max(st["steps"], 1)
    return {"h": case.solver.time_step, "wall": wall, "sim": float(result["time"][-1]),
            "python": spent["python"], "newton": st["newton_iterations"] / steps, "jac": st["jacobian_updates"],
            "alloc": float(np.max(allocations() - a0)) / steps, "rebuild": spent["rebuild_alloc"] / steps,
            "warned": any("memory allocations" in m for m in sim.system.messages),
            **{k: float(result.summary[k]) for k in MODAL_KEYS}}


def show(name: str, r: dict) -> None:
    print(f"{name:10s} h {r['h']:.1e} s: wall {r['wall']:6.1f} s for {r['sim']:.2f} s simulated = {r['wall'] / r['sim']:.2f} x "
          f"real time; per-step Python {r['python'] / r['wall']:.0%} of the wall; Newton {r['newton']:.2f}/step, "
          f"{r['jac']} Jacobian updates; Exudyn allocations {r['alloc']:.0f}/step ({r['rebuild']:.0f} from index-list "
          f"rebuilds); solver warning: {'yes' if r['warned'] else 'no'}", flush=True)


def modal(quick: bool) -> None:
    """Modal against segment span, linear and nonlinear R1, in the same process."""
    variants = {"linear": False} if quick else {"linear": False, "nonlinear": True}
    for name, nonlinear in variants.items():
        seg = run(nonlinear, end_time=2.0 if quick else 0.0, model="segments")
        show(f"{name} seg", seg)
        mod = run(nonlinear, end_time=2.0 if quick else 0.0, model="modal")
        show(f"{name} modal", mod)
        print("  modal vs segments: " + ", ".join(f"{k} {mod[k]:.5g} vs {seg[k]:.5g} ({mod[k] / seg[k] - 1:+.2%})"
                                                 for k in MODAL_KEYS)
              + f"; wall ratio modal/segments {mod['wall'] / seg['wall']:.2f}", flush=True)


def timed_parts(nonlinear: bool, end_time: float = 0.0) -> tuple[float, float, dict]:
    """(wall [s], simulated [s], {Exudyn timer: share of its total}) of one R1 run with Exudyn's
    CPU-time statistics on (printed by the solver, kept in the system's messages)."""
    import re

    import bridgetrain.system as system_layer
    plain = system_layer.dynamic_settings

    def with_timers(*args, **kwargs):
        s = plain(*args, **kwargs)
        s.show.computationTime = True
        s.timeIntegration.verboseMode = 1
        return s
    system_layer.dynamic_settings = with_timers
    raw = {"train": {"kind": "freight", "wagons": 10, "wagon": "12-132-loaded"}, "motion": {"speed": "80 km/h"},
           "solver": {"end_time": end_time}}
    if nonlinear:
        raw["nonlinear"] = dict(NONLINEAR)
    try:
        case = bt.Case.from_dict(raw)
        sim = Simulation(case)
        result = Result(name="r1", config_toml=case.toml, speed=case.speed)
        sim.run(result)
    finally:
        system_layer.dynamic_settings = plain
    lines = sim.system.messages
    last = max(i for i, m in enumerate(lines) if m.startswith("CPU-time statistics"))   # the main run's table
    parts = {}
    for m in lines[last:]:
        hit = re.match(r"^(?:__)?(\w[\w/ ]*?)\s*=\s*([0-9.eE+-]+)%$", m)
        if hit and not m.startswith("__"):
            parts[hit.group(1).strip()] = float(hit.group(2)) / 100.0
        hit = re.match(r"^total time\s*=\s*([0-9.]+) seconds", m)
        if hit:
            parts["total"] = float(hit.group(1))
    return result.solver_stats["solve_time"], float(result["time"][-1]), parts


def breakdown(quick: bool) -> None:
    """Each part of Exudyn's solve as a multiple of real time; the solver's own floor."""
    variants = {"linear": False} if quick else {"linear": False, "nonlinear": True}
    for name, nonlinear in variants.items():
        wall, simulated, parts = timed_parts(nonlinear, 2.0 if quick else 0.0)
        total = parts.pop("total")
        shown = sorted(((k, v) for k, v in parts.items() if v >= 0.005), key=lambda kv: -kv[1])
        print(f"{name}: solve {wall:.1f} s for {simulated:.2f} s simulated = {wall / simulated:.2f} x real time; "
              + ", ".join(f"{k} {v * total / simulated:.2f} x" for k, v in shown), flush=True)
        floor = 1.0 - parts.get("Python", 0.0) - parts.get("writeSolution", 0.0)
        print(f"  without per-step Python and outputs: {floor * total / simulated:.2f} x real time "
              f"(residual alone {parts.get('ODE2RHS', 0.0) * total / simulated:.2f} x)", flush=True)


def main() -> None:
    quick = "--quick" in sys.argv
    if "--modal" in sys.argv:
        modal(quick)
        return
    if "--breakdown" in sys.argv:
        breakdown(quick)
        return
    step = float(sys.argv[sys.argv.index("--step") + 1]) if "--step" in sys.argv else None
    variants = {"linear": False} if quick else {"linear": False, "nonlinear": True}
    for name, nonlinear in variants.items():
        base = run(nonlinear, h=step, end_time=2.0 if quick else 0.0)
        show(name, base)
        if quick:
            continue
        half = run(nonlinear, h=0.5 * base["h"])
        show(name, half)
        print("  step study, default vs half step: " + ", ".join(f"{k} {base[k]:.5g} vs {half[k]:.5g} "
                                                              f"({base[k] / half[k] - 1:+.2%})" for k in KEYS)
              + f"; wall ratio half/default {half['wall'] / base['wall']:.2f}", flush=True)


if __name__ == "__main__":
    main()
