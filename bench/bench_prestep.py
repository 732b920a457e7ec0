"""Per-step Python cost by component (issue 13, goal 1): R1 (10 loaded 12-132, 80 km/h) runs
3 s, then every component's per-step update (and end-of-step work) is replayed at that state,
8 batches of 100 calls, best batch kept (the machine's speed drifts); printed in microseconds
per step, for an ordinary step and for a step with the lagged updates (friction limits, profile
law) due. Compare versions by running it with each version's interpreter.

Run:  python bench/bench_prestep.py [--nonlinear]
"""
from __future__ import annotations

import sys
import time

import bridgetrain as bt
from bridgetrain.components.base import Step
from bridgetrain.result import Result
from bridgetrain.simulation import Simulation

NONLINEAR = {"friction": True, "clearances": True, "wheel_profile": "S1002"}


def main() -> None:
    raw = {"train": {"kind": "freight", "wagons": 10, "wagon": "12-132-loaded"}, "motion": {"speed": "80 km/h"},
           "solver": {"end_time": 3.0}}
    if "--nonlinear" in sys.argv:
        raw["nonlinear"] = dict(NONLINEAR)
    case = bt.Case.from_dict(raw)
    sim = Simulation(case)
    sim.run(Result(name="r1", config_toml=case.toml, speed=case.speed))
    t, calls, best = sim.system.time(), 100, {}
    for _ in range(8):
        spent = {}
        for slow in (False, True):
            for _ in range(calls):
                step = Step(t, slow, sim.dt)
                for phase, parts in (("update", sim.updating), ("end_step", sim.ending)):
                    for c in parts:
                        t0 = time.perf_counter()
                        getattr(c, phase)(sim.system, step)
                        key = (f"{type(c).__name__}.{phase}", slow)
                        spent[key] = spent.get(key, 0.0) + (time.perf_counter() - t0) / calls * 1e6
        for key, us in spent.items():
            best[key] = min(best.get(key, float("inf")), us)
    for slow in (False, True):
        rows = sorted(((k[0], v) for k, v in best.items() if k[1] == slow), key=lambda kv: -kv[1])
        print(f"{'step with the lagged updates' if slow else 'ordinary step'}: {sum(v for _, v in rows):.0f} us; "
              + ", ".join(f"{name} {us:.0f}" for name, us in rows if us >= 1.0), flush=True)


if __name__ == "__main__":
    main()
