"""Which time histories a study file keeps of a governing run, and how it stores them.

A study run with ``--histories governing`` (the HSLM and irregularity studies' default) keeps
every run's summary, configuration and attributes, and of its governing runs (StudyStore.
governing_runs) a chosen part of their time histories:

- every dataset without a time axis in full: envelopes, coordinates, static and LM71 envelopes,
  the train's axles (what the envelopes over the runs and the sign-off read);
- ``REPORT``, the run the report shows in detail (the largest governing metric over the study,
  report._governing): the histories the report draws of it (GOVERNING_HISTORIES plus the
  bearing forces, the segments' displacements, the link forces and moments, the wheel, coupler,
  brake and traction forces where the run has them);
- ``GOVERNING``, every other governing run: ``GOVERNING_HISTORIES`` (time, the midspan
  deflection and acceleration, the train's speed).

The bridge's kinematic histories (displacements, rotations, their rates: KINEMATIC_UNITS) of a
chosen run are stored as float32 (attribute ``stored_as``): 7 significant digits, where the
report prints at most 4 (tests/integration/test_history_selection.py builds the report of both
files and compares every number on it); forces, moments and time stay float64. Nothing is
decimated (the EN 1990 filter of the report's midspan acceleration reads every step).

A history left out is not written, as for a non-governing run; the run's attributes say which
(``histories_left_out``) and how to get them: ``bridgetrain run --from FILE RUN`` reruns it
exactly from its stored configuration. ``--histories governing-full`` keeps every history of the
governing runs (float64), ``--histories all`` every history of every run.
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np

FULL, REPORT, GOVERNING, NONE = "full", "report", "governing", "none"     # what a run keeps, most first
RANK = {NONE: 0, GOVERNING: 1, REPORT: 2, FULL: 3}

GOVERNING_HISTORIES = ("time", "bridge/midspan/displacement", "bridge/midspan/acceleration", "train/speed")
REPORT_HISTORIES = GOVERNING_HISTORIES + (
    "bridge/supports/force", "bridge/supports/longitudinal_force",      # bearing figures, sign-off bearing table
    "bridge/segments/displacement",                                    # deflection envelope
    "bridge/links/force", "bridge/links/moment",                       # moment and shear envelopes
    "train/wheels/normal_force", "train/wheels/lateral_force",          # wheel forces Q, Y
    "train/couplers/force", "train/brakes/force", "train/traction/force")
HISTORIES = {REPORT: REPORT_HISTORIES, GOVERNING: GOVERNING_HISTORIES}
KINEMATIC_UNITS = ("m", "m s-1", "m s-2", "rad", "rad s-1", "rad s-2")
STORED_AS = "float32 (computed in float64; rerun the run for float64: bridgetrain run --from FILE RUN)"


def tier(name: str, governing: set, report_run: str | None, mode: str) -> str:
    """What run ``name`` keeps: FULL with ``mode`` "all" (or "governing-full" for a governing
    run), REPORT for the report's run, GOVERNING for another governing run, NONE otherwise."""
    if mode == "all":
        return FULL
    if name not in governing:
        return NONE
    if mode == "governing-full":
        return FULL
    return REPORT if name == report_run else GOVERNING


def report_run(rows: dict, metric: str) -> str | None:
    """The run the report shows in detail among ``rows`` {name: summary row} (in run order):
    the first ok run with the largest finite ``metric`` (as report._governing picks it)."""
    best, value = None, -np.inf
    for name, row in rows.items():
        v = float(row.get(metric, np.nan)) if row.get("status") == "ok" else np.nan
        if np.isfinite(v) and v > value:
            best, value = name, v
    return best


def keeps(path: str, time_axis: bool, level: str) -> bool:
    """Whether a run kept at ``level`` writes dataset ``path``: every dataset without a time
    axis, and the histories of the level (all at FULL)."""
    return level == FULL or (level != NONE and (not time_axis or path in HISTORIES[level]))


def single(path: str, unit: str, time_axis: bool, level: str) -> bool:
    """Whether the dataset is stored as float32 at ``level``: a kinematic history of the bridge."""
    return level in (REPORT, GOVERNING) and time_axis and path.startswith("bridge/") and unit in KINEMATIC_UNITS


def select(result, level: str):
    """(the Result with the datasets a run kept at ``level`` writes, float32 where ``single``;
    the run attributes that say what was kept). FULL: the Result itself, no attributes."""
    if level == FULL:
        return result, {}
    datasets, left = {}, []
    for path, s in result.datasets.items():
        if not keeps(path, s.time_axis, level):
            left.append(path)
        elif single(path, s.units, s.time_axis, level):
            datasets[path] = replace(s, data=np.asarray(s.data, dtype=np.float32), attrs={**s.attrs, "stored_as": STORED_AS})
        else:
            datasets[path] = s
    return replace(result, datasets=datasets), run_attributes(level, sorted(left))


def run_attributes(level: str, left_out: list) -> dict:
    """The run attributes of a run kept at ``level`` with the histories ``left_out`` not written."""
    kept = ", ".join(HISTORIES[level])
    what = "the run the report shows in detail" if level == REPORT else "a governing run"
    return {"histories": f"chosen ({level}): {what}; the study kept its histories {kept} (those it has; the "
                         f"bridge's kinematic ones as float32), every dataset without a time axis, and left out "
                         f"histories_left_out; bridgetrain run --from FILE RUN reproduces the run in full "
                         f"(study --histories governing-full or all keeps them)",
            "histories_selection": level, "histories_left_out": ", ".join(left_out)}


def _copy(src_run, dst_run, name: str, ds) -> None:
    """Copy dataset ``ds`` of ``src_run`` to the same path ``name`` in ``dst_run``."""
    parent = name.rsplit("/", 1)[0] if "/" in name else ""
    src_run.file.copy(ds, dst_run.require_group(parent) if parent else dst_run, name=name.rsplit("/", 1)[-1])


def stored_level(run_group) -> str:
    """The level a stored run was kept at (attribute ``histories_selection``; FULL without one
    and with a time axis, NONE without either or stored with its summary only)."""
    from bridgetrain.hdf5io import SUMMARY_ONLY
    if run_group.attrs.get("histories", "") == SUMMARY_ONLY:
        return NONE
    level = run_group.attrs.get("histories_selection")
    if level is not None:
        return level.decode() if isinstance(level, bytes) else str(level)
    return FULL if "time" in run_group else NONE


def copy_selected(src_run, dst_run, level: str) -> None:
    """Copy the datasets of stored run ``src_run`` a run kept at ``level`` writes into group
    ``dst_run`` (float32 where ``single``) and set its attributes; the caller copies the
    configuration, input files and solver settings and re-attaches the dimension scales (hdf5io.reattach_dimensions).
    The scales of other axes than time are copied for the datasets kept only, as the writer
    makes them for the datasets it writes: the run is then stored as if written at ``level``
    at once (a study's file does not depend on the order its runs finished in)."""
    import h5py
    left: list[str] = []
    items: list = []
    scales: dict = {}
    used: set[str] = set()
    src_run.visititems(lambda name, obj: items.append((name, obj)) if isinstance(obj, h5py.Dataset) else None)
    for name, ds in items:
        if name == "config" or name.startswith(("inputs/", "solver/")):   # copied with the run's groups
            continue
        if name != "time" and ds.attrs.get("CLASS") == b"DIMENSION_SCALE":
            scales[name] = ds
            continue
        dims = [d.decode() if isinstance(d, bytes) else str(d) for d in ds.attrs.get("dims", [])]
        time_axis = name == "time" or (bool(dims) and dims[0] == "time")
        if not keeps(name, time_axis, level):
            left.append(name)
            continue
        parent = name.rsplit("/", 1)[0] if "/" in name else ""
        used.update(f"{parent}/{dim}" if parent else dim for dim in dims if dim != "time")
        unit = ds.attrs.get("units", "")
        unit = unit.decode() if isinstance(unit, bytes) else str(unit)
        if single(name, unit, time_axis, level) and ds.dtype == np.float64:
            out = dst_run.create_dataset(name, data=ds[()].astype(np.float32), compression="gzip", compression_opts=4,
                                         shuffle=True)
            for key, value in ds.attrs.items():
                if key not in ("DIMENSION_LIST", "REFERENCE_LIST"):
                    out.attrs[key] = value
            out.attrs["stored_as"] = STORED_AS
        else:
            _copy(src_run, dst_run, name, ds)
    for name in sorted(used & set(scales)):
        _copy(src_run, dst_run, name, scales[name])
    earlier = src_run.attrs.get("histories_left_out", "")     # a run kept at a higher level left these out already
    earlier = earlier.decode() if isinstance(earlier, bytes) else str(earlier)
    left += [n for n in earlier.split(", ") if n and n not in left]
    dst_run.attrs.update(run_attributes(level, sorted(left)))
