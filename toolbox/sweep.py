"""Speed sweeps: many runs of one case at different speeds, through any concurrent.futures Executor.

Workers receive a picklable run specification (the resolved TOML text, a run name and a speed)
and return a Result of numpy arrays; only the parent process writes HDF5.
"""
from __future__ import annotations

import os
from concurrent.futures import Executor, ProcessPoolExecutor, as_completed

import numpy as np

from bridgetrain.case import Case
from bridgetrain.errors import ConfigError
from bridgetrain.hdf5io import ResultsWriter


def parse_speeds_kmh(text: str) -> np.ndarray:
    """Speeds [m s-1] from ``START:STOP:STEP`` in km/h, STOP included (e.g. ``40:120:5``)."""
    parts = text.split(":")
    try:
        start, stop, step = (float(p) for p in parts)
    except ValueError:
        raise ConfigError("--speeds", text, "START:STOP:STEP in km/h, e.g. 40:120:5") from None
    if len(parts) != 3 or step <= 0 or start <= 0 or stop < start:
        raise ConfigError("--speeds", text, "START:STOP:STEP in km/h with 0 < START <= STOP and STEP > 0")
    n = int(np.floor((stop - start) / step + 1e-9)) + 1
    if n > 10000:
        raise ConfigError("--speeds", text, "at most 10000 speeds")
    return (start + step * np.arange(n)) / 3.6


def run_name(speed: float) -> str:
    """Run name for a speed [m s-1], e.g. ``v080.0kmh``."""
    return f"v{speed * 3.6:05.1f}kmh"


def _run_spec(spec: tuple[str, str, float]):
    """Worker entry point: (toml text, name, speed) -> Result."""
    from bridgetrain.simulation import run
    toml_text, name, speed = spec
    case = Case.from_toml_text(toml_text).with_changes({"motion.speed": speed})
    return run(case, name=name)


def sweep(case: Case, speeds, path, executor: Executor | None = None, workers: int | None = None,
          progress: bool = True) -> list:
    """Run ``case`` at every speed [m s-1] and write all runs and the summary to ``path``.

    Every case is validated before the first run starts. Runs go through ``executor`` (default:
    a process pool with ``workers`` processes). Returns the Results in speed order.
    """
    speeds = [float(v) for v in speeds]
    for v in speeds:  # validate all speeds up front: bad input never starts a run
        case.with_changes({"motion.speed": v})
    specs = [(case.toml, run_name(v), v) for v in speeds]
    own = executor is None
    if own:
        executor = ProcessPoolExecutor(max_workers=workers or os.cpu_count() or 1)
    bar = _progress_bar(len(specs), progress)
    results = {}
    try:
        with ResultsWriter(path, case.toml, {"study": "sweep"}, order=[s[1] for s in specs]) as writer:
            futures = {executor.submit(_run_spec, s): s[1] for s in specs}
            for fut in as_completed(futures):
                res = fut.result()
                results[res.name] = res
                writer.add(res)
                bar.update(1)
    finally:
        bar.close()
        if own:
            executor.shutdown(cancel_futures=True)
    return [results[s[1]] for s in specs if s[1] in results]


class _NoBar:
    def update(self, n):
        pass

    def close(self):
        pass


def _progress_bar(total: int, enabled: bool):
    if not enabled:
        return _NoBar()
    from tqdm import tqdm
    return tqdm(total=total, unit="run", desc="sweep")
