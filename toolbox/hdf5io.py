"""HDF5 results files (h5py): the documented, stable layout of docs/results.md.

    /                 attrs format="bridgetrain-results", format_version, bridgetrain_version,
                      exudyn_version, created (ISO 8601), complete (bool)
    /config           the resolved configuration (TOML text) of the file's case
    /inputs/          the input files /config names (track file, profiles, wagon and locomotive
                      files): one string dataset each with its whole content, attrs path, sha256
                      (bridgetrain.inputs; each run's own under /runs/<name>/inputs/); report and
                      run --from read them from here, never from the stored path
    /runs/<name>/     one group per run; attrs status, message, wall_time [s], time_reached [s],
                      speed [m s-1]; a "config" string dataset; solver/ (the solver settings it ran
                      with, bridgetrain.solver_settings: scalar datasets with units); time
                      (dimension scale) and outputs
    /summary/         run, status, speed, max_deflection, max_acceleration,
                      max_acceleration_en1990 (one entry per run, in run order)

Every dataset has a ``units`` attribute. Files are written to ``<path>.partial`` and renamed
when complete, so a reader never sees a half-written file under the final name; finished runs
are flushed to the partial file as they arrive.
"""
from __future__ import annotations

import contextlib
import datetime as _dt
import os
from pathlib import Path

import h5py
import numpy as np

from bridgetrain._version import __version__
from bridgetrain.errors import ConfigError

FORMAT = "bridgetrain-results"
FORMAT_VERSION = 1


def summary_units() -> dict:
    """{column: unit} of the numeric columns of /summary/: the run speed, then every numeric
    metric of the output catalogue."""
    from bridgetrain.catalogue import METRICS, TEXT, load_all

    load_all()
    return {"speed": "m s-1", **{name: m.unit for name, m in METRICS.items() if m.unit != TEXT}}


def summary_text_columns() -> list[str]:
    """The text metrics of the output catalogue (strings in /summary/, "" where a run has none)."""
    from bridgetrain.catalogue import METRICS, TEXT, load_all

    load_all()
    return [name for name, m in METRICS.items() if m.unit == TEXT]
_STR = h5py.string_dtype()


PARTIAL = ".partial"     # the suffix of a file being written (the longest name written next to an output)


def check_writable(path, name: str = "-o") -> Path:
    """Raise ConfigError naming the parameter ``name`` (before any run) if ``path`` cannot be
    written: an HDF5 name (.h5, .hdf5) in an existing folder where a file can actually be created
    (a probe file is made and removed: os.access says yes to root in /proc), not a folder, a name
    short enough for the folder's file system with the ``.partial`` suffix it is written under
    first, and not an existing file that is something other than a bridgetrain results file."""
    import tempfile

    p = Path(path)
    parent = p.parent if str(p.parent) else Path(".")
    if p.suffix not in (".h5", ".hdf5"):
        raise ConfigError(name, str(p), "an HDF5 file name ending in .h5 or .hdf5")
    if not parent.is_dir() or not os.access(parent, os.W_OK):
        raise ConfigError(name, str(p), "a path in an existing, writable folder")
    if p.is_dir():
        raise ConfigError(name, str(p), "a file name, not a folder")
    try:
        name_max, path_max = os.pathconf(parent, "PC_NAME_MAX"), os.pathconf(parent, "PC_PATH_MAX")
    except (OSError, ValueError):
        name_max, path_max = 255, 4096
    length = len(os.fsencode(p.name)) + len(PARTIAL)
    if length > name_max:
        raise ConfigError(name, str(p), f"a file name of at most {name_max - len(PARTIAL)} bytes (this one has "
                          f"{length - len(PARTIAL)}; the folder's file system allows {name_max}, and the file is "
                          f"written as NAME{PARTIAL} first)")
    if len(os.fsencode(os.path.abspath(p))) + len(PARTIAL) >= path_max:
        raise ConfigError(name, str(p), f"a path of fewer than {path_max - len(PARTIAL)} bytes in all")
    try:
        fd, probe = tempfile.mkstemp(dir=parent, prefix=".bridgetrain-probe-", suffix=PARTIAL)
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise ConfigError(name, str(p), "a path in a folder where files can be written "
                          f"(creating a file there fails: {exc.strerror or exc})") from None
    check_replaceable(p, name)
    return p


def write_header(file, complete: bool):
    """The root attributes every bridgetrain file has (format, versions, creation time,
    complete); returns the attribute set for more."""
    from bridgetrain._version import solver_version

    a = file.attrs
    a["format"], a["format_version"] = FORMAT, FORMAT_VERSION
    a["bridgetrain_version"], a["exudyn_version"] = __version__, solver_version()
    a["created"] = _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds")
    a["complete"] = bool(complete)
    return a


# run attr ``histories`` of a study run stored without its time histories (study --histories governing)
SUMMARY_ONLY = "summary only: the study kept the time histories of its governing runs; rerun this one with " \
               "bridgetrain run --from FILE RUN"


class ResultsWriter:
    """Write runs one by one into a results file; finish() renames it to its final name.

    Use as a context manager: on an exception the runs written so far are kept, the summary is
    written, the file is marked ``complete = False`` and still renamed, so nothing finished is lost.
    """

    def __init__(self, path, config_text: str, study: dict | None = None, order: list[str] | None = None,
                 inputs: dict | None = None):
        """``inputs`` {parameter: (path, bytes)}: the input files of ``config_text`` (/inputs/,
        bridgetrain.inputs); each run's own are stored with it (Result.inputs)."""
        from bridgetrain import inputs as files
        self.path = Path(path)
        self.partial = self.path.with_name(self.path.name + ".partial")
        self.file = h5py.File(self.partial, "w")
        a = write_header(self.file, complete=False)
        for k, v in (study or {}).items():
            a[k] = v
        cfg = self.file.create_dataset("config", data=config_text, dtype=_STR)
        cfg.attrs.update(units="", description="the file's resolved configuration (TOML)")
        files.write(self.file, inputs or {})
        self.file.create_group("runs")
        self.rows: list[dict] = []
        self.order = order

    def add(self, result, histories: bool = True, run_attrs: dict | None = None) -> None:
        """Write one run (a Result) and flush it to disk; without ``histories`` its summary,
        configuration and attributes only (attr ``histories`` says so). ``run_attrs``: more
        attributes of the run group (a study's chosen histories: history_selection)."""
        g = self.file["runs"].create_group(result.name)
        if not histories:
            g.attrs["histories"] = SUMMARY_ONLY
        g.attrs.update(run_attrs or {})
        g.attrs.update(status=result.status, message=result.message, wall_time=result.wall_time,
                       time_reached=result.time_reached, speed=result.speed,
                       finished_at=_dt.datetime.now(_dt.UTC).isoformat(timespec="seconds"))
        for key, value in result.solver_stats.items():
            g.attrs[f"solver_{key}"] = value
        if result.solver_messages:
            g.attrs["solver_messages"] = "\n".join(result.solver_messages)
        cfg = g.create_dataset("config", data=result.config_toml, dtype=_STR)
        cfg.attrs.update(units="", description="this run's resolved configuration (TOML): reruns exactly")
        from bridgetrain import inputs as files
        files.write(g, getattr(result, "inputs", None) or {})
        for path, value in getattr(result, "solver_settings", {}).items():   # with or without histories
            write_series(g, path, value)
        time = None
        if histories and "time" in result.datasets:
            time = write_series(g, "time", result.datasets["time"])
            time.make_scale("time")
        for path, series in (result.datasets.items() if histories else ()):
            if path == "time":
                continue
            ds = write_series(g, path, series)
            if series.time_axis and time is not None:
                ds.dims[0].attach_scale(time)
        units, text = summary_units(), summary_text_columns()
        unknown = set(result.summary) - set(units) - set(text)
        if unknown:
            raise KeyError(f"metrics {sorted(unknown)} are not in the output catalogue (toolbox/catalogue.py)")
        self.rows.append({"run": result.name, "status": result.status, "speed": result.speed,
                          **{k: result.summary.get(k, np.nan) for k in units if k != "speed"},
                          **{k: str(result.summary.get(k, "")) for k in text}})
        self.file.flush()

    def finish(self, complete: bool = True, order: list[str] | None = None) -> Path:
        """Write the summary (rows in ``order`` of run names if given), close, and move the file
        to its final name."""
        if order:
            rank = {name: k for k, name in enumerate(order)}
            self.rows.sort(key=lambda r: rank.get(r["run"], len(rank)))
        write_summary(self.file, self.rows)
        self.file.attrs["complete"] = complete
        self.file.close()
        try:
            os.replace(self.partial, self.path)
        except OSError:     # nothing half-written is left behind (check_writable should have refused it)
            self.partial.unlink(missing_ok=True)
            raise
        return self.path

    def __enter__(self):
        return self

    def __exit__(self, exc_type, exc, tb):
        if self.file.id.valid:
            self.finish(complete=exc_type is None, order=self.order)
        return False


def _metric_description(key: str) -> str:
    from bridgetrain.catalogue import METRICS
    return METRICS[key].description


def _as_text(value) -> str:
    return value.decode() if isinstance(value, bytes) else ("" if value is None else str(value))


def write_summary(file, rows: list, labels: dict | None = None) -> None:
    """/summary/: run, status (and label, with ``labels`` {run: label}), the speed and every
    metric of the output catalogue (NaN where a row lacks it), one entry per row in row order."""
    s = file.create_group("summary")
    columns = {"run": [r["run"] for r in rows], "status": [r["status"] for r in rows]}
    if labels is not None:
        columns["label"] = [labels.get(r["run"], "") for r in rows]
    text = summary_text_columns()
    columns.update({key: [_as_text(r.get(key, "")) for r in rows] for key in text})
    for key, values in columns.items():
        s.create_dataset(key, data=values, dtype=_STR).attrs["units"] = ""    # words: no unit
        if key in text:
            s[key].attrs["description"] = _metric_description(key)
    run = s["run"]
    run.make_scale("run")       # the run names are the summary's dimension (xarray: a table by run)
    for key in columns:
        if key != "run":
            s[key].dims[0].attach_scale(run)
    for key, unit in summary_units().items():
        ds = s.create_dataset(key, data=np.array([float(r.get(key, np.nan)) for r in rows], dtype=float))
        ds.attrs["units"] = unit
        ds.dims[0].attach_scale(run)


def write_series(group, path: str, series, catalogue_path: str | None = None):
    """Write one Series; it must be declared in the output catalogue with the same unit."""
    from bridgetrain.catalogue import lookup

    out = lookup(catalogue_path or path)
    if series.units != out.unit:
        raise ValueError(f"dataset {path!r} in {series.units!r}, the catalogue says {out.unit!r}")
    data = np.asarray(series.data)
    big = data.size >= 4096  # gzip (always available in h5py) for time series; small ones plain
    ds = group.create_dataset(path, data=data, **({"compression": "gzip", "compression_opts": 4, "shuffle": True} if big else {}))
    ds.attrs["units"] = series.units
    if out.dims:
        ds.attrs["dims"] = list(out.dims)
        labels = series.attrs.get("names")
        for k, dim in enumerate(out.dims):
            if k == 0 and dim == "time":
                continue   # the run's time scale, attached by the writer
            ds.dims[k].attach_scale(_dimension_scale(ds.parent, dim, ds.shape[k], labels))
    if series.description:
        ds.attrs["description"] = series.description
    for k, v in series.attrs.items():
        ds.attrs[k] = v
    return ds


AXIS_LABELS = {"component": ["x", "y", "z"], "force_component": ["N", "V_y", "V_z"],
               "moment_component": ["T", "M_y", "M_z"], "side": ["before", "after"], "rail": ["left", "right"]}


def _dimension_scale(group, dim: str, n: int, labels=None):
    """The dimension scale ``dim`` of length n in ``group`` (created on first use), so every
    axis of every dataset is a named netCDF dimension (xarray / h5netcdf open the file): its
    values are the item names when the dataset has ``names`` of that length, x/y/z for a
    ``component`` axis, else 0..n-1."""
    if dim in group:
        scale = group[dim]
        if scale.shape != (n,):
            raise ValueError(f"dimension {dim!r} of group {group.name} has length {scale.shape} and {n}: "
                             "give one of them another name in the output catalogue")
        return scale
    data: list[str] | np.ndarray
    if dim in AXIS_LABELS and n == len(AXIS_LABELS[dim]):
        data, dtype = AXIS_LABELS[dim], _STR
    elif labels is not None and len(labels) == n:
        data, dtype = [str(v) for v in labels], _STR
    else:
        data, dtype = np.arange(n), None
    scale = group.create_dataset(dim, data=data, dtype=dtype)
    scale.make_scale(dim)
    scale.attrs["units"] = ""
    scale.attrs["description"] = f"the {dim} axis: " + (", ".join(AXIS_LABELS[dim]) if dim in AXIS_LABELS else
                                                        "names" if dtype is not None else "index 0..n-1")
    return scale


def reattach_dimensions(run_group) -> None:
    """Dimension scales of a run group copied from another file: HDF5 copies the object
    references of the attachments as they were (pointing into the source file), so they are
    dropped and made again from each dataset's ``dims`` (the run's time, the other axes in the
    dataset's own group)."""
    datasets: list = []
    scales: list = []

    def visit(_name, obj):
        if isinstance(obj, h5py.Dataset):
            (scales if obj.attrs.get("CLASS") == b"DIMENSION_SCALE" else datasets).append(obj)

    run_group.visititems(visit)
    for obj in datasets + scales:
        for key in ("DIMENSION_LIST", "REFERENCE_LIST"):
            if key in obj.attrs:
                del obj.attrs[key]
    for scale in scales:
        scale.make_scale(scale.name.rsplit("/", 1)[-1])
    for ds in datasets:
        dims = ds.attrs.get("dims")
        if dims is None:
            continue
        for k, dim in enumerate(v.decode() if isinstance(v, bytes) else str(v) for v in dims):
            group = run_group if dim == "time" else ds.parent
            if dim in group:
                ds.dims[k].attach_scale(group[dim])


def write_results(path, results, config_text: str, study: dict | None = None, histories: bool = True,
                  inputs: dict | None = None, run_attrs: dict | None = None) -> Path:
    """Write a complete results file with the given runs (``histories`` False: summaries only).
    ``inputs``: the input files of ``config_text`` (default: the first run's, when its
    configuration is ``config_text``); ``run_attrs``: more attributes of every run group."""
    if inputs is None and results and results[0].config_toml == config_text:
        inputs = getattr(results[0], "inputs", None)
    with ResultsWriter(path, config_text, study, inputs=inputs) as w:
        for r in results:
            w.add(r, histories, run_attrs)
    return Path(path)


@contextlib.contextmanager
def damaged_file_guard(path):
    """Reading a results file a user handed over: anything missing, mistyped or unreadable in
    it becomes one ConfigError naming the file (exit 2), never a traceback."""
    try:
        yield
    except (ConfigError, BrokenPipeError):
        raise
    except (KeyError, ValueError, TypeError, IndexError, AttributeError, OSError, RuntimeError,
            UnicodeDecodeError) as exc:
        what = str(exc).strip().splitlines()[0][:120] if str(exc).strip() else type(exc).__name__
        raise ConfigError("file", str(path), "a complete bridgetrain results file (this one is damaged or "
                          f"incomplete: {what})") from None


def check_replaceable(path, name: str = "-o") -> None:
    """An existing output file may only be replaced if it is a bridgetrain results file."""
    p = Path(path)
    if not p.exists():
        return
    try:
        with h5py.File(p, "r") as f:
            ours = f.attrs.get("format") == FORMAT
    except (OSError, KeyError, ValueError, TypeError, RuntimeError):
        ours = False
    if not ours:
        raise ConfigError(name, str(p), "a new file, or a bridgetrain results file to replace "
                          "(this file is something else: it is left as it is)")


def check_run_target(path, name: str = "-o", source=None) -> None:
    """The file a single run is written to (``run``, ``run --from``, Result.save) must not be
    the file it is rerun from (``source``: ``run --from S.h5 RUN -o S.h5`` replaced an 8-run
    study with one run, issue 30 family 1), nor the file or index of a study, nor a results file
    of several runs: replacing it would lose them. ConfigError naming ``name`` and the file."""
    p = Path(path)
    if source is not None and p.exists():
        try:
            same = os.path.samefile(p, source)
        except OSError:
            same = False
        if same:
            raise ConfigError(name, str(p), f"a file other than the --from file {str(source)!r}: the run is read from "
                              "that file and would replace it (write it to a new file)")
    if Path(str(p) + ".runs").is_dir():
        raise ConfigError(name, str(p), "a file that is not the index of a study (its run folder "
                          f"{p.name}.runs is there: resume the study, or write the run to a new file)")
    if not p.exists():
        return
    try:
        with h5py.File(p, "r") as f:
            study = _as_text(f.attrs.get("study", ""))
            runs = len(f["runs"]) if isinstance(f.get("runs"), h5py.Group) else 0
    except (OSError, KeyError, ValueError, TypeError, RuntimeError):
        return      # not a results file: check_replaceable refuses it
    if study or runs > 1:
        what = f"the file of study {study!r} with {runs} run(s)" if study else f"a results file of {runs} runs"
        raise ConfigError(name, str(p), f"a new file, or a results file of one run to replace (this is {what}: it "
                          "is left as it is; write the run to a new file, or remove this one first)")


TIMING_ATTRIBUTES = {"created", "wall_time", "finished_at", "solver_solve_time"}   # when and how long, not what
_REFERENCES = {"DIMENSION_LIST", "REFERENCE_LIST"}     # HDF5 object references of the dimension scales


def file_differences(a, b) -> tuple[list[str], set[str]]:
    """(paths of the objects whose data, shape, type or presence differ, names of the attributes
    that differ anywhere) between HDF5 files ``a`` and ``b``: every dataset compared exactly
    (numpy array_equal, NaN equal to NaN), every attribute of every object but the dimension
    scales' object references. Two runs of the same study are the same study file when the
    attributes that differ are TIMING_ATTRIBUTES at most."""
    def same(x, y) -> bool:
        x, y = np.asarray(x), np.asarray(y)
        if x.shape != y.shape or x.dtype.kind != y.dtype.kind:
            return False
        return bool(np.array_equal(x, y, equal_nan=x.dtype.kind in "fc"))

    datasets: list[str] = []
    attributes: set[str] = set()
    with h5py.File(a, "r") as fa, h5py.File(b, "r") as fb:
        names_a: list[str] = []
        names_b: list[str] = []
        fa.visit(names_a.append)
        fb.visit(names_b.append)
        datasets += sorted(set(names_a) ^ set(names_b))
        for obj_a, obj_b in [(fa, fb)] + [(fa[n], fb[n]) for n in names_a if n in fb]:
            for key in (set(obj_a.attrs) | set(obj_b.attrs)) - _REFERENCES:
                if key not in obj_a.attrs or key not in obj_b.attrs or not same(obj_a.attrs[key], obj_b.attrs[key]):
                    attributes.add(key)
            if isinstance(obj_a, h5py.Dataset) and (not isinstance(obj_b, h5py.Dataset) or not same(obj_a[()], obj_b[()])):
                datasets.append(obj_a.name)
    return datasets, attributes


def open_results(path) -> h5py.File:
    """Open a bridgetrain results file read-only; ConfigError if it is missing or not one."""
    p = Path(path)
    try:
        f = h5py.File(p, "r")
    except (OSError, FileNotFoundError) as exc:
        raise ConfigError("file", str(p), "a readable bridgetrain HDF5 results file", str(exc).split(":")[0]) from None
    try:
        fmt = f.attrs.get("format")
    except (OSError, KeyError, ValueError, TypeError, RuntimeError):
        fmt = None
    if fmt != FORMAT:
        f.close()
        raise ConfigError("file", str(p), f"a bridgetrain results file (attribute format = {FORMAT!r})")
    try:
        version = int(f.attrs.get("format_version", 0))
    except (OSError, KeyError, TypeError, ValueError, RuntimeError):
        f.close()
        raise ConfigError("file", str(p), "a bridgetrain results file with an integer format_version") from None
    if version > FORMAT_VERSION:
        f.close()
        raise ConfigError("file", str(p), f"format_version <= {FORMAT_VERSION} (file has {version}; update bridgetrain)")
    return f
