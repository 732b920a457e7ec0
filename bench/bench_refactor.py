"""Before/after wall time of two installed versions, measured in one run.

Usage: python bench/bench_refactor.py PYTHON_BEFORE PYTHON_AFTER [--same-elements]
Each interpreter has one bridgetrain installed (e.g. the commit before the change in its own
venv, and this tree). The cases (R1 linear, R1 with every nonlinear element, one HSLM-A1
crossing of the default span), each at its version's defaults, run alternately, before/after,
each in a fresh process on one core, interleaved, best of ``repeats``; prints the wall times,
the after/before ratios and wall/simulated time. ``--same-elements``: the nonlinear R1 once more
without the element families added by the component refactor (side-bearer friction), for the
refactor's own cost (goal then: within 5 %).
"""
from __future__ import annotations

import json
import subprocess
import sys

CASES = {
    "R1 linear": {"train": {"kind": "freight", "wagons": 10}, "motion": {"speed": "80 km/h"}},
    "R1 nonlinear": {"train": {"kind": "freight", "wagons": 10}, "motion": {"speed": "80 km/h"},
                     "nonlinear": {"friction": True, "clearances": True, "wheel_profile": "S1002"}},
    "HSLM-A1 crossing": {"train": {"kind": "hslm", "name": "A1"}, "motion": {"speed": "300 km/h"}},
}
SCRIPT = """
import json, os, sys, time, bridgetrain as bt
if os.environ.get("BENCH_WITHOUT_FAMILIES"):   # the after-tree without the elements added since (side-bearer friction)
    import bridgetrain.nonlinear.families as families
    families.FAMILY_MODULES = ()
case = bt.Case.from_dict(json.loads(sys.argv[1]))
t0 = time.perf_counter(); r = bt.run(case); wall = time.perf_counter() - t0
print(json.dumps({"wall": wall, "simulated": r.time_reached, "ok": r.ok}))
"""


def measure(python: str, case: dict, without_families: bool = False) -> dict:
    import os
    env = {**os.environ, **({"BENCH_WITHOUT_FAMILIES": "1"} if without_families else {})}
    out = subprocess.run(["taskset", "-c", "0", python, "-c", SCRIPT, json.dumps(case)], capture_output=True,
                         text=True, check=True, env=env)
    return json.loads(out.stdout.strip().splitlines()[-1])


def main(before: str, after: str, repeats: int = 2, same_elements: bool = False) -> None:
    for name, case in CASES.items():
        runs = {"before": [], "after": []}
        for _ in range(repeats):   # interleaved, so a drift of the machine's speed hits both
            runs["before"].append(measure(before, case))
            runs["after"].append(measure(after, case))
        b, a = (min(runs[k], key=lambda r: r["wall"]) for k in ("before", "after"))
        print(f"{name}: before {b['wall']:.2f} s, after {a['wall']:.2f} s for {a['simulated']:.2f} s simulated "
              f"(after/before {a['wall'] / b['wall']:.3f}; wall/simulated {a['wall'] / a['simulated']:.2f})", flush=True)
        if same_elements and "nonlinear" in case:   # the same elements as before: the refactor's own cost
            runs = {"before": [], "after": []}
            for _ in range(repeats):
                runs["before"].append(measure(before, case))
                runs["after"].append(measure(after, case, without_families=True))
            b, a = (min(runs[k], key=lambda r: r["wall"]) for k in ("before", "after"))
            print(f"{name}, same elements (no side-bearer friction): before {b['wall']:.2f} s, after "
                  f"{a['wall']:.2f} s (after/before {a['wall'] / b['wall']:.3f})", flush=True)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2], same_elements="--same-elements" in sys.argv)
