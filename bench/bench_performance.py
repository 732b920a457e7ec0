"""Issue 29's table: R1 (10 loaded 12-132 wagons, default 33.6 m span, 80 km/h) linear, with
every nonlinear element, and with every nonlinear element on an ERRI-low track (seed 1), each
the whole process of one run (interpreter start, imports, build, statics, solve, outputs) on
one core, before and after, interleaved (a drift of the machine's speed hits both), best of
``--repeats``.

Usage: python bench/bench_performance.py BEFORE_TREE [AFTER_TREE] [--repeats N] [--quick]

A tree is a source checkout (its toolbox/, models/, nonlinear/, studies/); the bench links it
as the package ``bridgetrain`` in a temporary folder put first on PYTHONPATH, so both versions
run in this interpreter's environment (AFTER_TREE defaults to this checkout). Printed per case:
wall and CPU time [s] of the process, simulated time [s], wall and CPU / simulated time (the
real-time factor; CPU is what the process itself used, the figure to trust on a shared
machine), after/before ratios, and the summaries' relative differences (EN deck acceleration,
dQ/Q, deflection, M_y): what the change did to the answers.
--quick: 2 s simulated instead of the whole crossing.
"""
from __future__ import annotations

import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

NONLINEAR = {"friction": True, "clearances": True, "wheel_profile": "S1002"}
R1 = {"train": {"kind": "freight", "wagons": 10, "wagon": "12-132-loaded"}, "motion": {"speed": "80 km/h"}}
CASES = {
    "R1 linear": R1,
    "R1 nonlinear": {**R1, "nonlinear": NONLINEAR},
    "R1 nonlinear ERRI-low": {**R1, "nonlinear": NONLINEAR, "track": {"irregularity": "ERRI-low", "irregularity_seed": 1}},
}
KEYS = ("max_acceleration_en1990", "max_wheel_unloading", "max_deflection", "max_moment")
SCRIPT = """
import json, sys
import bridgetrain as bt
r = bt.run(bt.Case.from_dict(json.loads(sys.argv[1])))
print(json.dumps({"simulated": r.time_reached, "ok": r.ok, "message": r.message,
                  "summary": {k: float(r.summary[k]) for k in json.loads(sys.argv[2]) if k in r.summary}}))
"""


def package_alias(tree: Path, folder: Path) -> Path:
    """``folder``/bridgetrain linking the tree's packages as setup.cfg maps them; ``folder``."""
    pkg = folder / "bridgetrain"
    pkg.mkdir(parents=True)
    for f in (tree / "toolbox").iterdir():
        (pkg / f.name).symlink_to(f)
    for d in ("models", "nonlinear", "studies"):
        (pkg / d).symlink_to(tree / d)
    return folder


def measure(alias: Path, case: dict) -> dict:
    """One run in a fresh process pinned to core 0: wall and CPU time [s] of the whole process."""
    env = {**os.environ, "PYTHONPATH": str(alias), "MPLBACKEND": "Agg"}
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    out = subprocess.run(["taskset", "-c", "0", sys.executable, "-c", SCRIPT, json.dumps(case), json.dumps(KEYS)],
                         capture_output=True, text=True, check=True, env=env, cwd=tempfile.gettempdir())
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return {"wall": wall, "cpu": cpu, **json.loads(out.stdout.strip().splitlines()[-1])}


def main() -> None:
    import argparse
    parser = argparse.ArgumentParser(description="issue 29's before/after table (module docstring)")
    parser.add_argument("before_tree", type=Path)
    parser.add_argument("after_tree", type=Path, nargs="?", default=Path(__file__).resolve().parents[1])
    parser.add_argument("--repeats", type=int, default=1)
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--cases", default=",".join(CASES), help="comma-separated case names")
    opts = parser.parse_args()
    before_tree, after_tree, repeats, quick = opts.before_tree.resolve(), opts.after_tree.resolve(), opts.repeats, opts.quick
    chosen = {name: CASES[name] for name in opts.cases.split(",")}
    with tempfile.TemporaryDirectory() as tmp:
        aliases = {"before": package_alias(before_tree, Path(tmp) / "before"),
                   "after": package_alias(after_tree, Path(tmp) / "after")}
        print(f"before: {before_tree}\nafter:  {after_tree}\none core (taskset -c 0), whole process, best of {repeats}")
        print("| case | before wall / CPU [s] | after wall / CPU [s] | simulated [s] | before CPU x real time | "
              "after CPU x real time | after/before CPU | answers after vs before |")
        print("| --- | --- | --- | --- | --- | --- | --- | --- |")
        for name, case in chosen.items():
            case = json.loads(json.dumps(case))
            if quick:
                case["solver"] = {"end_time": 2.0}
            runs: dict[str, list] = {"before": [], "after": []}
            for _ in range(repeats):
                for which in ("before", "after"):
                    runs[which].append(measure(aliases[which], case))
            b, a = (min(runs[k], key=lambda r: r["cpu"]) for k in ("before", "after"))
            sim = a["simulated"]
            diffs = ", ".join(f"{k} {a['summary'][k] / b['summary'][k] - 1:+.2%}" for k in KEYS
                              if k in a["summary"] and k in b["summary"] and b["summary"][k])
            print(f"| {name} | {b['wall']:.1f} / {b['cpu']:.1f} | {a['wall']:.1f} / {a['cpu']:.1f} | {sim:.2f} | "
                  f"{b['cpu'] / b['simulated']:.2f} | {a['cpu'] / sim:.2f} | {a['cpu'] / b['cpu']:.3f} | {diffs} |",
                  flush=True)


if __name__ == "__main__":
    main()
