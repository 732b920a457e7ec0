"""Benchmark (issue 29, goal 2): peak memory (resident set size) of a single R1 run and of a
short resonance study, per process (the study's parent and each of its workers).

R1: 10 loaded 12-132 wagons, the 33.6 m default span, 80 km/h (the built-in default case's
train). The study: ``bridgetrain study resonance`` on the built-in default case with ``--speeds``
(default 60:80:5 km/h: 5 speeds x 2 variants = 10 runs) on ``--workers`` processes (default 2),
``--histories`` as given (default: the study's, "all"). Each command runs in a fresh process;
this one samples the resident set size of it and of every process it starts (psutil, every
0.1 s) and prints the peak of the parent and of each worker, and the largest resident set any
descendant reached (``ru_maxrss`` of the children, which catches peaks between two samples).

Run:  python bench/bench_memory.py [--r1] [--study] [--speeds A:B:S] [--workers N]
          [--histories all|governing] [--python PYTHON ...]
      (neither --r1 nor --study: both; --python: interpreters to compare, one after the other in
      this run, e.g. the commit before the change in its own environment and this tree)
Goal: <= 1.5 GB per process, whatever the number of runs.
"""
from __future__ import annotations

import argparse
import json
import resource
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

R1 = {"train": {"kind": "freight", "wagons": 10, "wagon": "12-132-loaded"}, "motion": {"speed": "80 km/h"}}
GB = 1024 ** 3

SINGLE = """
import json, resource, sys
import bridgetrain as bt
r = bt.run(bt.Case.from_dict(json.loads(sys.argv[1])))
arrays = sum(s.data.nbytes for s in r.datasets.values())
print(json.dumps({"status": r.status, "arrays": arrays, "peak": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024}))
"""


class Sampler:
    """Peak resident set size [B] of a process and of each of its descendants, sampled."""

    def __init__(self, pid: int, period: float = 0.1):
        import psutil
        self.root, self.period = psutil.Process(pid), period
        self.peaks: dict[int, tuple[str, int]] = {}
        self.running = True
        self.thread = threading.Thread(target=self._loop, daemon=True)
        self.thread.start()

    def _loop(self):
        import psutil
        while self.running:
            try:
                procs = [self.root] + self.root.children(recursive=True)
            except psutil.Error:
                return
            for p in procs:
                try:
                    rss = p.memory_info().rss
                    name = "parent" if p.pid == self.root.pid else " ".join(p.cmdline()[1:3])[:40] or p.name()
                except psutil.Error:
                    continue
                if rss > self.peaks.get(p.pid, ("", 0))[1]:
                    self.peaks[p.pid] = (name, rss)
            time.sleep(self.period)

    def stop(self) -> dict:
        self.running = False
        self.thread.join(timeout=2.0)
        return self.peaks


def measure(cmd: list[str]) -> tuple[dict, float, str]:
    """({pid: (name, peak RSS)}, wall time [s], stdout) of ``cmd`` and every process it starts."""
    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, text=True)
    sampler = Sampler(proc.pid)
    out, _ = proc.communicate()
    peaks = sampler.stop()
    if proc.returncode != 0:
        raise SystemExit(f"{' '.join(cmd[:6])}... exited with {proc.returncode}")
    return peaks, time.perf_counter() - t0, out


def single(python: str) -> None:
    peaks, wall, out = measure([python, "-c", SINGLE, json.dumps(R1)])
    info = json.loads(out.strip().splitlines()[-1])
    print(f"  R1 single run: {info['status']}, {wall:.0f} s, peak RSS {info['peak'] / GB:.2f} GB "
          f"(sampled {max(r for _, r in peaks.values()) / GB:.2f} GB); its Result's arrays {info['arrays'] / 1e6:.0f} MB")


def study(python: str, speeds: str, workers: int, histories: str | None) -> None:
    before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "resonance.h5"
        cmd = [python, "-c", "import sys; from bridgetrain.cli import main; sys.exit(main())", "study", "resonance",
               "-o", str(out), "--speeds", speeds, "--workers", str(workers), "-q"]
        if histories:
            cmd += ["--histories", histories]
        peaks, wall, _ = measure(cmd)
        import h5py
        with h5py.File(out, "r") as f:
            runs = len(f["runs"])
        size = out.stat().st_size
    largest = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    parent = next(r for n, r in peaks.values() if n == "parent")
    workers_rss = sorted((r for n, r in peaks.values() if n != "parent"), reverse=True)
    print(f"  resonance study, {runs} runs, --workers {workers}, --histories {histories or 'all'}: {wall:.0f} s, "
          f"file {size / 1e6:.0f} MB")
    print(f"    peak RSS parent {parent / GB:.2f} GB; workers/helpers " + ", ".join(f"{r / GB:.2f}" for r in workers_rss)
          + f" GB; largest process (ru_maxrss) {max(largest, before) * 1024 / GB:.2f} GB")


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--r1", action="store_true")
    p.add_argument("--study", action="store_true")
    p.add_argument("--speeds", default="60:80:5")
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--histories", default=None, choices=("all", "governing"))
    p.add_argument("--python", nargs="+", default=[sys.executable])
    a = p.parse_args(argv)
    both = not (a.r1 or a.study)
    for python in a.python:
        print(python)
        if a.r1 or both:
            single(python)
        if a.study or both:
            study(python, a.speeds, a.workers, a.histories)


if __name__ == "__main__":
    main()
