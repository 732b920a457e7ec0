"""Benchmark: bridgetrain (Exudyn rigid-segment span) vs a modal-superposition baseline.

Measured in the same run on the same machine, reported as ratios:
  1. one HSLM-A1 crossing of the default 33.6 m span at 200 km/h;
  2. a 20-speed sweep (HSLM-A1, 100..290 km/h) with 1 and 2 worker processes.
The baseline integrates the first 10 Euler-Bernoulli modes of the same span under the same
moving forces with the average-acceleration Newmark scheme, vectorised over modes (numpy).

Run:  python bench/bench_foundation.py [--quick]
"""
from __future__ import annotations

import argparse
import math
import os
import tempfile
import time

import numpy as np

import bridgetrain as bt
from bridgetrain.sweep import sweep


def modal_baseline(case, n_modes: int = 10) -> float:
    """Peak midspan deflection [m] by modal superposition (Newmark, gamma = 1/2, beta = 1/4)."""
    p = case.span
    L, mu, EI, zeta = p.length, p.mass_per_length, p.EI_vertical, p.damping_ratio
    j = np.arange(1, n_modes + 1)
    w = (j * math.pi / L) ** 2 * math.sqrt(EI / mu)
    c, k = 2 * zeta * w, w ** 2
    h = case.solver.time_step
    n = int(round(case.solver.end_time / h)) + 1
    offsets, loads = case.axle_positions, case.axle_loads
    q, qd = np.zeros(n_modes), np.zeros(n_modes)
    qdd = np.zeros(n_modes)
    keff = k + 2 * c / h + 4 / h ** 2
    phi_mid = np.sin(j * math.pi / 2)
    peak = 0.0
    for step in range(1, n):
        x = case.motion.position(step * h) - offsets
        on = (x >= 0) & (x <= L)
        f = (2 / (mu * L)) * (np.sin(np.outer(j, x[on]) * math.pi / L) @ loads[on])
        rhs = f + (4 / h ** 2) * q + (4 / h) * qd + qdd + c * ((2 / h) * q + qd)
        q_new = rhs / keff
        qd_new = 2 / h * (q_new - q) - qd
        qdd = 4 / h ** 2 * (q_new - q) - 4 / h * qd - qdd
        q, qd = q_new, qd_new
        peak = max(peak, float(phi_mid @ q))
    return peak


def timed(fn, *args, **kw):
    t0 = time.perf_counter()
    out = fn(*args, **kw)
    return time.perf_counter() - t0, out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="5 speeds instead of 20")
    args = ap.parse_args()
    case = bt.Case.from_dict({"train": {"kind": "hslm", "name": "A1"}, "motion": {"speed": "200 km/h"}})
    print(f"machine: {os.cpu_count()} cores; span {case.config['bridge']['preset']}, N = "
          f"{case.config['bridge']['segments']}, h = {case.solver.time_step} s, "
          f"simulated {case.end_time():.2f} s")
    t_bt, res = timed(bt.run, case)
    t_modal, peak = timed(modal_baseline, case)
    print(f"single HSLM-A1 crossing: bridgetrain {t_bt:.2f} s (real-time ratio {t_bt / case.end_time():.3f}), "
          f"modal baseline {t_modal:.2f} s, ratio {t_bt / t_modal:.1f}x; "
          f"peak deflection {res.summary['max_deflection'] * 1e3:.3f} mm vs modal {peak * 1e3:.3f} mm")
    speeds = np.linspace(100, 290, 5 if args.quick else 20) / 3.6
    t_modal_sweep = sum(timed(modal_baseline, case.with_changes({"motion.speed": v}))[0] for v in speeds)
    with tempfile.TemporaryDirectory() as tmp:
        for workers in (1, 2):
            t_sweep, _ = timed(sweep, case, speeds, os.path.join(tmp, f"s{workers}.h5"), workers=workers, progress=False)
            print(f"{len(speeds)}-speed sweep, {workers} worker(s): {t_sweep:.1f} s ({t_sweep / len(speeds):.2f} s/run), "
                  f"modal baseline (serial) {t_modal_sweep:.1f} s, ratio {t_sweep / t_modal_sweep:.1f}x")
            if workers == 1:
                t1 = t_sweep
        print(f"speed-up 2 workers vs 1: {t1 / t_sweep:.2f}x")


if __name__ == "__main__":
    main()
