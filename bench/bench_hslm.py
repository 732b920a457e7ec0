"""Benchmark (issue 13, goals 2-3): the EN 1991-2 HSLM envelope on the 15 m benchmark span,
A1..A10 at 140..420 km/h every 10 km/h (290 crossings), with the modal span on one core (in one
process: the modal model and the static influence lines are made once), against the segment
span for the trains of ``--trains`` (default A1, A5, A10; ``--all`` every train): wall time per
crossing and in total, the peak EN deck acceleration and deflection of each train over the
speeds and their modal / segment difference, all measured in this run.

Run:  python bench/bench_hslm.py [--all] [--study | --study-only]   (--study: also time ``bridgetrain study hslm``
      with the modal span, one worker, results written to a temporary folder)
"""
from __future__ import annotations

import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import bridgetrain as bt

SPEEDS = np.arange(140.0, 420.0 + 1e-9, 10.0)
TRAINS = [f"A{k}" for k in range(1, 11)]
KEYS = ("max_acceleration_en1990", "max_deflection")


def envelope(model: str, trains) -> tuple[dict, float, int]:
    out, n, t0 = {}, 0, time.perf_counter()
    for train in trains:
        peaks = {k: 0.0 for k in KEYS}
        for v in SPEEDS:
            r = bt.run(bt.Case.from_dict({"bridge": {"preset": "benchmark-hslm-15", "model": model},
                                          "train": {"kind": "hslm", "name": train}, "motion": {"speed": f"{v} km/h"}}))
            if not r.ok:
                raise SystemExit(f"{model} {train} {v}: {r.message}")
            for k in KEYS:
                peaks[k] = max(peaks[k], r.summary[k])
            n += 1
        out[train] = peaks
    return out, time.perf_counter() - t0, n


def main() -> None:
    modal, wall_m, n_m = envelope("modal", TRAINS)
    print(f"modal span: {n_m} crossings in {wall_m:.1f} s ({wall_m / n_m * 1e3:.0f} ms each, the first "
          "includes building the modal model)")
    compared = TRAINS if "--all" in sys.argv else ["A1", "A5", "A10"]
    seg, wall_s, n_s = envelope("segments", compared)
    print(f"segment span: {n_s} crossings in {wall_s:.1f} s ({wall_s / n_s * 1e3:.0f} ms each); "
          f"per crossing segments / modal = {wall_s / n_s / (wall_m / n_m):.1f}")
    print("\npeaks over the speeds, modal / segments - 1:")
    for t in compared:
        print(f"  {t:4s} " + ", ".join(f"{k} {modal[t][k]:.4g} ({modal[t][k] / seg[t][k] - 1:+.2%})" for k in KEYS))
    gov = max(TRAINS, key=lambda t: modal[t]["max_acceleration_en1990"])
    print(f"\nmodal envelope: largest EN deck acceleration {modal[gov]['max_acceleration_en1990']:.3f} m/s2 ({gov}), "
          f"largest deflection {max(m['max_deflection'] for m in modal.values()) * 1e3:.2f} mm")
    if "--study" in sys.argv:
        study_command()


def study_command() -> None:
    """The same 290 crossings through ``bridgetrain study hslm`` as a user runs it (one worker,
    the HDF5 file written): keeping the governing runs' histories (the study's default) and all."""
    for histories in ("governing", "all"):
        with tempfile.TemporaryDirectory() as tmp:
            out = Path(tmp) / "hslm.h5"
            t0 = time.perf_counter()
            subprocess.run([sys.executable, "-m", "bridgetrain.cli", "study", "hslm", "--set",
                            'bridge.preset="benchmark-hslm-15"', "--set", 'bridge.model="modal"', "--set",
                            "nonlinear.friction=false", "--speeds", "140:420:10", "--histories", histories,
                            "--workers", "1", "-q", "-o", str(out)], check=True)
            print(f"bridgetrain study hslm --histories {histories} (modal, 1 worker, 290 crossings, HDF5 written): "
                  f"{time.perf_counter() - t0:.1f} s, file {out.stat().st_size / 1e6:.0f} MB", flush=True)


if __name__ == "__main__":
    if "--study-only" in sys.argv:
        study_command()
    else:
        main()
