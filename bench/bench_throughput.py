"""Benchmark (issue 29, goal 3): the irregularity study's runs on one process and on a dask
cluster of 2 workers, measured in one run: wall times, the scaling ratio (goal >= 1.8) and
whether the two study files are identical.

The study: ``bridgetrain study irregularity`` on the built-in default case (R1) with
``solver.end_time`` = ``--end-time`` (default 6 s of the crossing), ``--speeds`` (default
70:80:10 km/h), ``--realisations`` per speed (default 3) and ``--variants`` (default linear: an
ERRI-low run with every nonlinear element spends over a minute in its first 0.5 s): 6 runs of
some 25 s each on one core. First with ``workers=1`` (in this process, no cluster running),
then through the runner's scheduler path (``scheduler`` = the address of a
``dask.distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True)`` started
for that pass; its start is not timed, the workers' first import of bridgetrain is).
``--repeat`` runs both again, alternating, and reports each pair's ratio.

The workers run as docs/studies.md's cluster recipe starts them: dask's statistical profiler
off (``distributed.worker.profile.enabled`` False; it samples the running thread's stack every
10 ms). ``--worker-profile`` leaves it on (dask's default) to measure what it costs: an idle
2-worker LocalCluster used 0.15 cores of this 2-core machine with it, 0.09 without.

Identical: bridgetrain.hdf5io.file_differences — every dataset of the two files (/summary,
/study, every run's histories, configuration and inputs) equal with numpy (array_equal), and
every attribute equal except TIMING_ATTRIBUTES (the files' creation time, each run's wall time,
solve time and finish time); the bench lists the attributes that differ.

Needs the optional extra dask (pip install 'bridgetrain[dask]').
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import h5py

import bridgetrain as bt
from bridgetrain import studies
from bridgetrain.hdf5io import TIMING_ATTRIBUTES, file_differences


def cpu_seconds() -> float:
    """CPU time [s] (user + system) so far of this process and every process it started (the
    cluster's workers and nannies)."""
    import psutil
    total = 0.0
    me = psutil.Process()
    for p in [me] + me.children(recursive=True):
        try:
            times = p.cpu_times()
            total += times.user + times.system
        except psutil.Error:
            pass
    return total


RUN = """
import json, sys, time
import bridgetrain as bt
case = bt.Case.from_toml(None, json.loads(sys.argv[1])).with_changes(json.loads(sys.argv[2]))
t0 = time.process_time()
bt.run(case)
print(time.process_time() - t0)
"""


def ceiling(end_time: float, changes: dict) -> tuple[float, float, float]:
    """(CPU time [s] of one run alone, the mean of two at once, the machine's scaling ceiling)."""
    cmd = [sys.executable, "-c", RUN, json.dumps({"solver.end_time": end_time}), json.dumps(changes)]

    def start():
        return subprocess.Popen(cmd, stdout=subprocess.PIPE, text=True, cwd=tempfile.gettempdir())

    def seconds(proc) -> float:
        out, _ = proc.communicate()
        return float(out.strip().splitlines()[-1])
    alone = seconds(start())
    pair = [start(), start()]
    together = sum(seconds(p) for p in pair) / 2.0
    return alone, together, 2.0 * alone / together


def study(case, path: Path, options: dict, workers: int | None = None, scheduler: str | None = None):
    """(wall time [s], CPU time [s] of this process and its children) of one study."""
    c0, t0 = cpu_seconds(), time.perf_counter()
    results = studies.run("irregularity", case, path, options, workers=workers, scheduler=scheduler, progress=False)
    wall = time.perf_counter() - t0
    failed = [n for n, r in results.items() if not r.ok]
    if failed:
        raise SystemExit(f"runs failed: {failed}")
    return wall, cpu_seconds() - c0


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--end-time", type=float, default=6.0)
    p.add_argument("--speeds", default="70:80:10")
    p.add_argument("--realisations", type=int, default=3)
    p.add_argument("--variants", default="linear")
    p.add_argument("--repeat", type=int, default=1)
    p.add_argument("--worker-profile", action="store_true", help="keep dask's worker profiler on (its default)")
    a = p.parse_args(argv)
    import dask
    from dask.distributed import LocalCluster

    case = bt.Case.from_toml(None, {"solver.end_time": a.end_time})
    options = {"speeds": a.speeds, "realisations": a.realisations, "variants": a.variants.split(",")}
    worker_config = {} if a.worker_profile else {"distributed.worker.profile.enabled": False}
    print(f"irregularity study, {a.speeds} km/h, {a.realisations} realisations, {a.variants}, end_time "
          f"{a.end_time} s; dask LocalCluster 2 workers x 1 thread, profiler "
          f"{'on' if a.worker_profile else 'off'}")
    study_def = studies.get("irregularity")
    _, specs = study_def.plan(case, studies.python_options(study_def, options))
    alone, together, top = ceiling(a.end_time, dict(specs[0].changes))
    print(f"  the machine: run {specs[0].name} alone {alone:.1f} s CPU, beside another {together:.1f} s: "
          f"two processes at once scale {top:.2f}x at most")
    with tempfile.TemporaryDirectory() as tmp:
        for k in range(a.repeat):
            one, two = Path(tmp) / f"single{k}.h5", Path(tmp) / f"dask{k}.h5"
            load = os.getloadavg()[0]
            t1, c1 = study(case, one, options, workers=1)
            with dask.config.set(worker_config), \
                    LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
                t2, c2 = study(case, two, options, scheduler=cluster.scheduler_address)
            inside = []
            for path in (one, two):
                with h5py.File(path, "r") as f:
                    runs = len(f["runs"])
                    inside.append(sum(float(r.attrs["wall_time"]) for r in f["runs"].values()))
            datasets, attributes = file_differences(one, two)
            same = not datasets and attributes <= TIMING_ATTRIBUTES
            print(f"  {runs} runs: single process {t1:.1f} s, dask 2 workers {t2:.1f} s, scaling {t1 / t2:.2f}x "
                  f"({t1 / t2 / top:.0%} of the machine's {top:.2f}x) "
                  f"(the runs' own wall times add up to {inside[0]:.1f} s and {inside[1]:.1f} s; CPU time of this "
                  f"process and its workers {c1:.1f} s and {c2:.1f} s, {c1 / t1:.2f} and {c2 / t2:.2f} cores on average; "
                  f"load average {load:.1f} before, {os.getloadavg()[0]:.1f} after: other work on the machine takes "
                  "the rest); "
                  f"files identical: {'yes' if same else 'NO'} (attributes that differ: "
                  f"{', '.join(sorted(attributes)) or 'none'}; datasets that differ: {len(datasets)}"
                  + (f", e.g. {datasets[:5]}" if datasets else "") + ")")


if __name__ == "__main__":
    main()
