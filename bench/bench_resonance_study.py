"""Before/after wall time of the default resonance study (issue 13: "the default resonance study
(linear + nonlinear) wall time on 2 workers before and after"), measured in one run.

Usage: python bench/bench_resonance_study.py PYTHON [PYTHON ...] [--workers 2] [--speeds A:B:S]
Each interpreter has one bridgetrain installed (e.g. the commit before the change in its own venv,
and this tree). For each, one after the other, the whole command ``bridgetrain study resonance
-o FILE --workers 2`` on the built-in default case (R1 with every nonlinear element, 40..120 km/h
every 5 km/h plus the predicted resonance speeds, linear and nonlinear) runs in a fresh process;
prints its wall time, peak memory and, against the first interpreter, the time ratio and the
change of every run's EN deck acceleration, wheel unloading and deflection (median, extremes).
Takes 10..20 min per interpreter on the 2-core machine.
"""
from __future__ import annotations

import argparse
import resource
import subprocess
import tempfile
import time
from pathlib import Path

import h5py
import numpy as np

KEYS = ("max_acceleration_en1990", "max_wheel_unloading", "max_deflection")


def study(python: str, out: Path, workers: int, speeds: str | None) -> float:
    cmd = [python, "-m", "bridgetrain.cli", "study", "resonance", "-o", str(out), "--workers", str(workers), "-q"]
    if speeds:
        cmd += ["--speeds", speeds]
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True)
    return time.perf_counter() - t0


def summary(path: Path) -> dict:
    with h5py.File(path, "r") as f:
        s = f["summary"]
        runs = s["run"].asstr()[()]
        return {k: dict(zip(runs, s[k][()])) for k in KEYS}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("pythons", nargs="+")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--speeds", default=None, help="START:STOP:STEP km/h (default: the study's own)")
    args = ap.parse_args()
    results = []
    with tempfile.TemporaryDirectory() as tmp:
        for k, python in enumerate(args.pythons):
            out = Path(tmp) / f"s{k}.h5"
            before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
            wall = study(python, out, args.workers, args.speeds)
            peak = max(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss, before) / 1e6
            results.append((python, wall, summary(out)))
            print(f"{python}: {wall / 60:.1f} min ({wall:.0f} s), peak memory of a process {peak:.1f} GB", flush=True)
    base = results[0]
    for python, wall, s in results[1:]:
        print(f"\n{python} against {base[0]}: time ratio {base[1] / wall:.2f}x")
        for key in KEYS:
            ratio = np.array([s[key][n] / base[2][key][n] - 1 for n in base[2][key]])
            print(f"  {key}: median {np.median(ratio):+.2%}, {ratio.min():+.2%} .. {ratio.max():+.2%}; "
                  f"largest {max(base[2][key].values()):.4g} -> {max(s[key].values()):.4g}")


if __name__ == "__main__":
    main()
