"""Result of one run: named time series with units, the run status and summary metrics.

Plots and the HDF5 writer read a Result (or the file); nothing here runs a simulation.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from bridgetrain.series import Series  # noqa: F401 (bridgetrain.result.Series: its name since it began)


@dataclass
class Result:
    """A run: ``status`` "ok" or "failed" (then ``message`` and ``time_reached`` [s] say why).

    ``datasets`` maps paths relative to the run group (e.g. ``"bridge/midspan/displacement"``)
    to ``Series``; ``summary`` holds the per-run metrics of the ``/summary`` table.
    """

    name: str
    config_toml: str
    speed: float
    status: str = "ok"
    message: str = ""
    wall_time: float = 0.0
    time_reached: float = 0.0
    datasets: dict = field(default_factory=dict)
    summary: dict = field(default_factory=dict)
    solver_stats: dict = field(default_factory=dict)  # steps, newton_iterations, jacobian_updates, ...
    solver_messages: list = field(default_factory=list)  # what the solver printed (kept here, never shown)
    inputs: dict = field(default_factory=dict, repr=False)  # {parameter: (path, bytes)}: the input files (Case.inputs)
    solver_settings: dict = field(default_factory=dict, repr=False)  # {"solver/<name>": Series}: Case.solver's

    def __getitem__(self, path: str) -> np.ndarray:
        return self.datasets[path].data

    @property
    def time(self) -> np.ndarray:
        """Output times [s]."""
        return self.datasets["time"].data if "time" in self.datasets else np.zeros(0)

    @property
    def ok(self) -> bool:
        """Whether the run finished (status ``ok``)."""
        return self.status == "ok"

    def save(self, path) -> None:
        """Write this run alone as a bridgetrain results file (atomically), with its input files
        (``inputs``). The path is checked first as the CLI's ``-o`` of ``run`` is
        (hdf5io.check_writable: .h5/.hdf5 in a writable folder, not a folder, a name the file
        system takes, an existing file only if it is a results file of one run, check_run_target)
        and taken as every writer takes it (bridgetrain.output_lock: a file a study or run is
        writing is refused): ConfigError naming ``path`` otherwise, nothing written."""
        from bridgetrain.hdf5io import check_run_target, check_writable, write_results
        from bridgetrain.output_lock import OutputLock
        target = check_writable(path, "path")
        with OutputLock(target, "Result.save", name="path"):
            check_run_target(target, "path")
            write_results(target, [self], self.config_toml)
