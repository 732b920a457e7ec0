"""Benchmark (issue 29): how often to renew the Newton Jacobian after a wheel is re-targeted to
the next segment (toolbox/system.py RETARGET_JACOBIAN_INTERVAL). R1 (10 loaded 12-132 wagons,
the default 33.6 m span, 80 km/h), linear and with every nonlinear element, the first
``--end-time`` seconds (default 3), each interval in a fresh process pinned to core 0,
interleaved, best of ``--repeats`` (default 2). Printed: Newton iterations per step, Jacobian
updates, the solve's wall time [s], and the EN deck acceleration (what the interval does to the
answer: within the Newton tolerance).

Run:  python bench/bench_jacobian_interval.py [--end-time S] [--repeats N] [--intervals 1,25,50,never]
"""
from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile

NONLINEAR = {"friction": True, "clearances": True, "wheel_profile": "S1002"}
SCRIPT = """
import json, sys
import bridgetrain as bt
import bridgetrain.system as system_layer
case, interval = json.loads(sys.argv[1]), int(sys.argv[2])
system_layer.RETARGET_JACOBIAN_INTERVAL = interval
r = bt.run(bt.Case.from_dict(case))
s = r.solver_stats
print(json.dumps({"iterations": s["newton_iterations"] / s["steps"], "jacobians": s["jacobian_updates"],
                  "solve": s["solve_time"], "en": float(r.summary["max_acceleration_en1990"])}))
"""
NEVER = 10 ** 9


def measure(case: dict, interval: int) -> dict:
    out = subprocess.run(["taskset", "-c", "0", sys.executable, "-c", SCRIPT, json.dumps(case), str(interval)],
                         capture_output=True, text=True, check=True, cwd=tempfile.gettempdir())
    return json.loads(out.stdout.strip().splitlines()[-1])


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--end-time", type=float, default=3.0)
    p.add_argument("--repeats", type=int, default=2)
    p.add_argument("--intervals", default="never,1,25,50")
    a = p.parse_args(argv)
    intervals = [NEVER if v == "never" else int(v) for v in a.intervals.split(",")]
    base = {"train": {"kind": "freight", "wagons": 10, "wagon": "12-132-loaded"}, "motion": {"speed": "80 km/h"},
            "solver": {"end_time": a.end_time}}
    for label, case in (("linear", base), ("every nonlinear element", {**base, "nonlinear": NONLINEAR})):
        best: dict = {}
        for _ in range(a.repeats):
            for n in intervals:
                m = measure(case, n)
                if n not in best or m["solve"] < best[n]["solve"]:
                    best[n] = m
        print(f"R1 {label}, {a.end_time:g} s, best of {a.repeats}:")
        for n in intervals:
            m = best[n]
            print(f"  renewed {'never' if n == NEVER else f'within {n} steps'}: {m['iterations']:.2f} iterations "
                  f"per step, {m['jacobians']} Jacobians, solve {m['solve']:.2f} s, EN deck acceleration "
                  f"{m['en']:.6f} m/s2", flush=True)


if __name__ == "__main__":
    main()
