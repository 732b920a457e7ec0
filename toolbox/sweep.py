"""Speed sweeps: many runs of one case at different speeds, the "sweep" study of the study
registry (studies/sweep.py; toolbox/runner.py: any concurrent.futures Executor, the parent the
only HDF5 writer, resumable study file), with the speed grid parsed from km/h.
"""
from __future__ import annotations

from concurrent.futures import Executor

import numpy as np

from bridgetrain.case import Case
from bridgetrain.errors import ConfigError


def parse_speeds_kmh(text: str) -> np.ndarray:
    """Speeds [m s-1] from ``START:STOP:STEP`` in km/h, STOP included (e.g. ``40:120:5``)."""
    parts = text.split(":")
    try:
        start, stop, step = (float(p) for p in parts)
    except ValueError:
        raise ConfigError("--speeds", text, "START:STOP:STEP in km/h, e.g. 40:120:5") from None
    if len(parts) != 3 or not np.all(np.isfinite([start, stop, step])) or step <= 0 or start <= 0 or stop < start:
        raise ConfigError("--speeds", text, "START:STOP:STEP in km/h, finite, with 0 < START <= STOP and STEP > 0")
    n = int(np.floor((stop - start) / step + 1e-9)) + 1
    if n > 10000:
        raise ConfigError("--speeds", text, "at most 10000 speeds")
    return (start + step * np.arange(n)) / 3.6


def run_name(speed: float) -> str:
    """Run name for a speed [m s-1], e.g. ``v080.0kmh`` (studies/sweep.py)."""
    from bridgetrain.studies.sweep import run_name as name
    return name(speed)


def sweep(case: Case, speeds, path, executor: Executor | None = None, workers: int | None = None,
          progress: bool = True, scheduler: str | None = None) -> list:
    """Run ``case`` at every speed [m s-1] into the study file ``path`` (the "sweep" study of
    bridgetrain.studies: validated up front, resumable, one atomic file per finished run).
    Returns the Results run now (status, summary; time histories are in the file), in speed
    order (runs already in the file are skipped)."""
    from bridgetrain import studies
    from bridgetrain.runner import run_study

    study = studies.get("sweep")
    parameters, specs = study.plan(case, {"speeds": [float(v) for v in speeds]})
    results = run_study("sweep", parameters, case, specs, path, executor=executor, workers=workers,
                        scheduler=scheduler, progress=progress)
    return [results[s.name] for s in specs if s.name in results]
