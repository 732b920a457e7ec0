"""Benchmark (issue 29, goal 3): the irregularity study's runs on one process and on a dask
cluster of 2 workers, measured in one run: wall times, the scaling ratio (goal >= 1.8) and
whether the two study files are identical.

The study: ``bridgetrain study irregularity`` on the built-in default case (R1 with every
nonlinear element) with ``solver.end_time`` = ``--end-time`` (default 4 s of the crossing),
``--speeds`` (default 70:80:10 km/h), ``--realisations`` per speed (default 3), variant
"nonlinear": 6 runs, each of some 15 s on one core. First with ``workers=1`` (in this
process), then through the runner's scheduler path (``scheduler`` = the address of a
``dask.distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True)`` started
here; its start is not timed, the workers' first import of bridgetrain is). ``--repeat`` runs
both again, alternating, and reports each pair's ratio.

Identical: every dataset of the two files (/summary, /study, every run's histories, configuration
and inputs) equal with numpy (exactly: array_equal), and every attribute equal except the
timing ones (TIMING: the files' creation time, each run's wall time and finish time); the bench
lists the attributes that differ.

Run:  python bench/bench_throughput.py [--end-time S] [--speeds A:B:S] [--realisations N] [--repeat N]
Needs the optional extra dask (pip install 'bridgetrain[dask]').
"""
from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import h5py
import numpy as np

import bridgetrain as bt
from bridgetrain import studies

TIMING = {"created", "wall_time", "finished_at"}     # attributes that say when and how long, not what
REFERENCES = {"DIMENSION_LIST", "REFERENCE_LIST"}     # HDF5 object references of the dimension scales


def file_differences(a: Path, b: Path) -> tuple[list[str], set[str]]:
    """(datasets or groups that differ, names of the attributes that differ) between two HDF5 files."""
    datasets: list[str] = []
    attributes: set[str] = set()
    with h5py.File(a, "r") as fa, h5py.File(b, "r") as fb:
        names_a, names_b = [], []
        fa.visit(names_a.append)
        fb.visit(names_b.append)
        if set(names_a) != set(names_b):
            datasets += sorted(set(names_a) ^ set(names_b))
        for obj_a, obj_b in [(fa, fb)] + [(fa[n], fb[n]) for n in names_a if n in fb]:
            for key in set(obj_a.attrs) | set(obj_b.attrs):
                if key in REFERENCES:
                    continue
                va, vb = obj_a.attrs.get(key), obj_b.attrs.get(key)
                if va is None or vb is None or not np.array_equal(np.asarray(va), np.asarray(vb)):
                    attributes.add(key)
            if isinstance(obj_a, h5py.Dataset):
                if not isinstance(obj_b, h5py.Dataset) or obj_a.shape != obj_b.shape or obj_a.dtype != obj_b.dtype \
                        or not np.array_equal(obj_a[()], obj_b[()]):
                    datasets.append(obj_a.name)
    return datasets, attributes


def study(case, path: Path, options: dict, workers: int | None = None, scheduler: str | None = None) -> float:
    t0 = time.perf_counter()
    results = studies.run("irregularity", case, path, options, workers=workers, scheduler=scheduler, progress=False)
    wall = time.perf_counter() - t0
    failed = [n for n, r in results.items() if not r.ok]
    if failed:
        raise SystemExit(f"runs failed: {failed}")
    return wall


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--end-time", type=float, default=4.0)
    p.add_argument("--speeds", default="70:80:10")
    p.add_argument("--realisations", type=int, default=3)
    p.add_argument("--repeat", type=int, default=1)
    a = p.parse_args(argv)
    from dask.distributed import LocalCluster

    case = bt.Case.from_dict({"solver": {"end_time": a.end_time}})
    options = {"speeds": a.speeds, "realisations": a.realisations, "variants": ["nonlinear"]}
    with tempfile.TemporaryDirectory() as tmp, \
            LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        print(f"irregularity study, {a.speeds} km/h, {a.realisations} realisations, nonlinear, end_time "
              f"{a.end_time} s; dask LocalCluster 2 workers x 1 thread at {cluster.scheduler_address}")
        for k in range(a.repeat):
            one, two = Path(tmp) / f"single{k}.h5", Path(tmp) / f"dask{k}.h5"
            t1 = study(case, one, options, workers=1)
            t2 = study(case, two, options, scheduler=cluster.scheduler_address)
            with h5py.File(one, "r") as f:
                runs = len(f["runs"])
            datasets, attributes = file_differences(one, two)
            same = not datasets and attributes <= TIMING
            print(f"  {runs} runs: single process {t1:.1f} s, dask 2 workers {t2:.1f} s, scaling {t1 / t2:.2f}x; "
                  f"files identical: {'yes' if same else 'NO'} (attributes that differ: "
                  f"{', '.join(sorted(attributes)) or 'none'}; datasets that differ: {len(datasets)}"
                  + (f", e.g. {datasets[:5]}" if datasets else "") + ")")


if __name__ == "__main__":
    main()
