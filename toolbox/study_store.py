"""Study files: many runs in one HDF5 file, resumable and safe against kill -9.

Layout (a superset of the results-file layout of hdf5io.py, so every reader of results files
reads study files):
    /                  attrs format, format_version, versions, created, complete, study (name),
                       study_parameters (JSON), fingerprint (of study, parameters, config, runs)
    /config            the study's base configuration (TOML); each run has its own under /runs
    /inputs/           the input files of the base configuration (bridgetrain.inputs); each run has
                       its own under /runs/<name>/inputs (in the complete file a hard link to the
                       base's where they are the same data: stored once)
    /runs/<name>/      the runs; each also has attrs label (e.g. "linear"/"nonlinear")
    /summary/          run, label, status, speed and every metric, one entry per finished run

Safety: while the study runs, each finished run is written to its own file
``<file>.runs/<name>.h5`` (written as .partial, then renamed: atomic on POSIX) and the study file
is rewritten (again .partial + rename) as an index whose /runs entries are HDF5 external links
into those files. A kill at any moment leaves the last complete index and every finished run
file; nothing half-written is ever under a final name. When every run is done, the runs are
copied into one self-contained study file (atomically) and the run folder is removed.
Re-running the same study on the same file skips the runs already there (a different study or
different parameters on the same file is refused: bad input, nothing touched).

Runs added while the study runs (``extend``: a speed study's peak refinement, in rounds) join the
planned ones; the fingerprint stays that of the plan (the study, its parameters, configuration and
planned runs), so a refined file, complete or not, is resumed by the same study. A run file of a
killed session that no plan names yet stays in the run folder until a later ``extend`` names it
(then it counts as finished if its configuration is the one planned) or the study completes.
"""
from __future__ import annotations

import hashlib
import json
import logging
import os
import shutil
import time
from pathlib import Path

import h5py
import numpy as np

from bridgetrain import history_selection as selection
from bridgetrain.errors import ConfigError
from bridgetrain.hdf5io import (
    FORMAT,
    SUMMARY_ONLY,
    reattach_dimensions,
    summary_text_columns,
    summary_units,
    write_header,
    write_results,
    write_series,
    write_summary,
)
from bridgetrain.inputs import GROUP as INPUTS, write as write_inputs

_STR = h5py.string_dtype()
HISTORIES = ("all", "governing", "governing-full")    # what a study keeps of its runs' time histories
INDEX_INTERVAL = 1.0                # s, the least time between two rewrites of the index during a study
log = logging.getLogger("bridgetrain")


def check_histories(histories: str) -> str:
    """``histories`` if it is one of HISTORIES, else ConfigError naming ``--histories``."""
    if histories not in HISTORIES:
        raise ConfigError("--histories", histories, "one of " + ", ".join(HISTORIES))
    return histories


class StudyStore:
    """The study file at ``path`` for runs named in ``order`` with labels."""

    def __init__(self, path, study: str, parameters: dict, config_text: str, order: list[str], labels: dict,
                 planned: dict | None = None, histories: str = "all", governing_metric: str = "max_acceleration_en1990",
                 inputs: dict | None = None):
        """``planned``: {run name: its resolved configuration (TOML)}; a run file left in the run
        folder is reused only when its stored configuration is the planned one. ``histories``:
        "all" keeps every run's time histories; "governing" the chosen ones of the governing runs
        only (``governing_runs``; which: bridgetrain.history_selection), "governing-full" every
        one of the governing runs; the others keep their summary, configuration and attributes.
        ``inputs`` {parameter: (path, bytes)}: the base configuration's input files (Case.inputs),
        stored under /inputs and part of the fingerprint (a file resumed with other data in its
        input files is refused)."""
        self.histories, self.governing_metric = check_histories(histories), governing_metric
        self._cache: dict = {}      # run name -> (summary row, histories kept), read once per file
        self._stored_levels: dict = {}  # run name -> what its file keeps (history_selection), read once per file
        self._last_index = -np.inf  # time.monotonic() of the last index rewrite
        self.path = Path(path)
        self.planned = dict(planned or {})
        self.runs_dir = self.path.with_name(self.path.name + ".runs")
        self.study, self.parameters, self.config_text = study, parameters, config_text
        self.order, self.labels = list(order), dict(labels)
        self._names = set(self.order)
        self.inputs = dict(inputs or {})
        from bridgetrain.inputs import sha256
        data = [[p, path, sha256(b)] for p, (path, b) in sorted(self.inputs.items())]
        blob = json.dumps([study, parameters, config_text, self.order] + ([data] if data else []), sort_keys=True,
                          default=str)
        self.fingerprint = hashlib.sha256(blob.encode()).hexdigest()[:16]

    # --- what is done ------------------------------------------------------------
    def check(self) -> bool:
        """Refuse a file of another study (ConfigError); True if this study is complete in it."""
        if not self.path.exists():
            return False
        try:
            with h5py.File(self.path, "r") as f:
                fmt, fp, complete = f.attrs.get("format"), f.attrs.get("fingerprint"), bool(f.attrs.get("complete", False))
                name = f.attrs.get("study", "?")
        except OSError:
            raise ConfigError("-o", str(self.path), "a new file or a readable study file of this study") from None
        if fmt != FORMAT or fp != self.fingerprint:
            raise ConfigError("-o", str(self.path), "a new file, or the file of this same study to resume it "
                              f"(it holds {name!r} with other parameters or runs, or other data in its input files)")
        return complete

    def start(self) -> None:
        """Write the (empty, incomplete) index of a new study before its first run starts, so the
        file exists under its final name whenever a run file does (issue 30 family 16: killed
        just after its first run, the study had a run file and no index yet)."""
        if not self.path.exists():
            self._write_file(copy=False)

    def extend(self, names: list[str], labels: dict, planned: dict | None = None) -> None:
        """Add runs to the study (after the planned ones, in this order): their labels and
        planned configurations; the fingerprint does not change. Names already in the study are
        ignored."""
        new = [n for n in dict.fromkeys(names) if n not in self._names]
        self.order += new
        self._names.update(new)
        self.labels.update({n: labels.get(n, "") for n in new})
        self.planned.update({n: t for n, t in (planned or {}).items() if n in new})

    def __contains__(self, name: str) -> bool:
        return name in self._names

    def finished(self, names=None) -> set:
        """Names of the runs already finished (ok or failed); ``names``: of those only."""
        if self.check():
            with h5py.File(self.path, "r") as f:
                keys = set(f["runs"].keys())
            return keys if names is None else keys & set(names)
        wanted = self._names if names is None else set(names) & self._names
        if not self.runs_dir.is_dir():
            return set()
        done = set()
        for p in self.runs_dir.glob("*.h5"):
            if p.stem not in wanted:
                continue
            if self._matches_plan(p):
                done.add(p.stem)
            else:
                log.warning("%s: run file %s is from other parameters (its configuration differs from the "
                            "planned one): it is run again", self.path, p.name)
                p.unlink()
        return done

    def _matches_plan(self, run_file: Path) -> bool:
        """A finished run file that holds the planned configuration of its run."""
        if run_file.stem not in self.planned:
            return not self.planned      # no plan given (the store used directly): the name decides
        try:
            with h5py.File(run_file, "r") as f:
                text = f["runs"][run_file.stem]["config"][()]
        except (OSError, KeyError, ValueError, TypeError):
            return False
        text = text.decode() if isinstance(text, bytes) else str(text)
        return text == self.planned[run_file.stem]

    # --- which runs keep their histories -------------------------------------------
    def governing_runs(self, rows: dict) -> set:
        """Names of the governing runs among ``rows`` {name: summary row}: for every metric the
        run with its largest value over the study, and per label the run with the largest
        ``governing_metric`` (the run the report shows in detail, and each variant's worst)."""
        ok = [(name, row) for name, row in rows.items() if row.get("status") == "ok"]
        keep = set()

        def largest(items, key):
            values = [(float(row.get(key, np.nan)), name) for name, row in items]
            values = [(v, name) for v, name in values if np.isfinite(v)]
            if values:
                keep.add(max(values, key=lambda vn: vn[0])[1])
        for key in summary_units():
            if key != "speed":
                largest(ok, key)
        for label in {self.labels.get(name, "") for name, _ in ok}:
            largest([(n, r) for n, r in ok if self.labels.get(n, "") == label], self.governing_metric)
        return keep

    def _finished_rows(self) -> dict:
        """{run name: summary row} of the runs on disk (read once per run file)."""
        return {name: self._row(name, p)[0] for name, p in self._run_files()}

    def _row(self, name: str, path: Path):
        if name not in self._cache:
            with h5py.File(path, "r") as src:
                row = self._rows([(name, path)])[0]
                kept = src["runs"][name].attrs.get("histories", "") != SUMMARY_ONLY
            self._cache[name] = (row, kept)
        return self._cache[name]

    def _strip(self, name: str, path: Path, level: str = selection.NONE) -> None:
        """Rewrite a run file without its time histories, or with those a run kept at ``level``
        keeps (history_selection.copy_selected), atomically: .partial, then rename."""
        partial = path.with_name(path.name + ".partial")
        with h5py.File(path, "r") as src, h5py.File(partial, "w") as dst:
            dst.attrs.update(src.attrs)
            for key in ("config", "summary", "inputs"):
                if key in src:
                    src.copy(src[key], dst)
            run = dst.create_group("runs").create_group(name)
            run.attrs.update(src["runs"][name].attrs)
            for key in ("config", "inputs", "solver"):
                if key in src["runs"][name]:
                    src.copy(src["runs"][name][key], run)
            if level == selection.NONE:
                run.attrs["histories"] = SUMMARY_ONLY
                for key in ("histories_selection", "histories_left_out"):
                    if key in run.attrs:
                        del run.attrs[key]
            else:
                selection.copy_selected(src["runs"][name], run, level)
                reattach_dimensions(run)
        os.replace(partial, path)
        self._cache[name] = (self._cache[name][0], level != selection.NONE)
        self._stored_levels[name] = level

    # --- writing -----------------------------------------------------------------
    def add(self, result) -> None:
        """Write one finished run atomically, then the index (at most once a second: the run
        files are what a resume reads; ``finish`` always writes it). A run whose results cannot
        be written (an output the file refuses) is recorded as failed, with the reason, and the
        study goes on: no half-written run file stays. With ``histories`` "governing" a run that
        governs so far is written with its histories, any other with its summary (configuration,
        attributes) only, and the runs it displaced are rewritten to their level or their
        summaries (_settle_histories; each rewrite atomic): nothing is held in memory, a study's memory does not grow with its runs
        (issue 29: the held Results, 170 MB each for R1, took the parent of the default
        resonance study to GBs), and a kill leaves every governing run on disk with its
        histories (a run written full and displaced before the kill is stripped on resume)."""
        self.runs_dir.mkdir(exist_ok=True)
        path = self.runs_dir / f"{result.name}.h5"
        if self.histories == "all":
            self._write_run(path, result, True)
        else:
            self._write_run(path, result, result.name in self.governing_runs(self._rows_with(result)) and result.ok)
            self._settle_histories()        # the runs this one displaced: to their level or their summary
        if time.monotonic() - self._last_index >= INDEX_INTERVAL:
            self._write_file(copy=False)

    def _rows_with(self, result) -> dict:
        """The finished runs' summary rows and ``result``'s, by run name, in run order (as
        ``_finished_rows``: a tie for a governing metric goes to the run planned first, however
        the runs finished)."""
        return self._in_order({**self._finished_rows(),
                               result.name: {"run": result.name, "status": result.status, **result.summary}})

    def _in_order(self, rows: dict) -> dict:
        """``rows`` {run name: row} in run order (names not planned last)."""
        rank = {n: k for k, n in enumerate(self.order)}
        return dict(sorted(rows.items(), key=lambda item: rank.get(item[0], len(rank))))

    def _levels(self, rows: dict) -> dict:
        """{run name: what it keeps of its histories} among the finished ``rows`` {name: summary
        row} (history_selection.tier: full, report, governing or none)."""
        ordered = self._in_order(rows)
        governing, report = self.governing_runs(ordered), selection.report_run(ordered, self.governing_metric)
        return {name: selection.tier(name, governing, report, self.histories) for name in ordered}

    def _write_run(self, path: Path, result, histories: bool) -> None:
        """Write run file ``path`` of ``result``: with ``histories`` (and a governing study) the
        ones its level keeps (history_selection), else its summary only."""
        from dataclasses import replace
        study = {"study": self.study, "label": self.labels.get(result.name, "")}
        run_attrs: dict = {}
        chosen = histories and self.histories != "all" and result.ok
        if chosen:
            level = self._levels(self._rows_with(result))[result.name]
            histories = level != selection.NONE
            result, run_attrs = selection.select(result, level) if histories else (result, {})
        self._cache.pop(result.name, None)
        self._stored_levels.pop(result.name, None)
        try:
            write_results(path, [result], result.config_toml, study, histories=histories, run_attrs=run_attrs)
        except (KeyError, ValueError, TypeError) as exc:
            path.unlink(missing_ok=True)
            failed = replace(result, status="failed", message=f"results not written: {exc}", datasets={}, summary={})
            write_results(path, [failed], result.config_toml, study)

    def add_histories(self, result) -> None:
        """Write a governing run again with its time histories (a rerun of a run whose held
        Result a kill lost; ``missing_histories``), then the others to their levels."""
        self._write_run(self.runs_dir / f"{result.name}.h5", result, True)
        self._settle_histories()

    def missing_histories(self) -> list[str]:
        """Governing runs (of every finished run) stored without their histories: none in a file
        this version wrote (a governing run is written with them), but a study killed under an
        earlier version (it held them in memory until the end) lost them; the runner runs them
        again (a run reruns exactly from its stored configuration)."""
        if self.histories == "all":
            return []
        files = dict(self._run_files())
        governing = self.governing_runs(self._finished_rows())
        return [n for n in self.order if n in governing and not self._row(n, files[n])[1]]

    def _settle_histories(self) -> None:
        """Governing mode: the runs that no longer govern rewritten to their summaries, those
        stored with more histories than their level keeps now to that level (after each run's
        write, and at the end: full files a kill left between a write and these rewrites)."""
        if self.histories == "all":
            return
        files = dict(self._run_files())
        governing = self.governing_runs(self._finished_rows())
        for name, p in files.items():
            if name not in governing and self._row(name, p)[1]:
                self._strip(name, p)
        self._select_histories()

    def _select_histories(self) -> None:
        """Governing mode: a run stored with more histories than its level keeps now (the
        report's run displaced by a later one, a full file of an earlier version) rewritten to
        that level (history_selection.copy_selected; atomically: .partial, then rename)."""
        files = dict(self._run_files())
        levels = self._levels(self._finished_rows())
        for name, path in files.items():
            want = levels.get(name, selection.NONE)
            if want == selection.NONE:
                continue            # the strip's
            if name not in self._stored_levels:
                with h5py.File(path, "r") as src:
                    self._stored_levels[name] = selection.stored_level(src["runs"][name])
            if selection.RANK[self._stored_levels[name]] > selection.RANK[want]:
                self._strip(name, path, want)

    def finish(self, post=None, complete: bool = True) -> Path:
        """All runs done (or the study stopped): one self-contained file if every run is there
        and ``complete`` (False: the study has runs still to add, e.g. its refinement was
        stopped: the index only), with the study-level results of ``post(summary)`` ({path:
        Series}) under /study/."""
        if self.runs_dir.is_dir():
            self._settle_histories()
        done = self.finished()
        if self.check():
            shutil.rmtree(self.runs_dir, ignore_errors=True)
            return self.path
        if complete and done >= self._names:
            extras = post(self.summary()) if post is not None else {}
            self._write_file(copy=True, extras=extras)
            shutil.rmtree(self.runs_dir, ignore_errors=True)
        else:
            self._write_file(copy=False)
        return self.path

    def _run_files(self) -> list:
        done = {p.stem: p for p in self.runs_dir.glob("*.h5")} if self.runs_dir.is_dir() else {}
        return [(name, done[name]) for name in self.order if name in done]

    def summary(self) -> dict:
        """{metric: array} of the finished runs in run order (plus run, label, status lists)."""
        rows = list(self._finished_rows().values())
        out: dict[str, list | np.ndarray] = {"run": [r["run"] for r in rows],
                                             "label": [self.labels.get(r["run"], "") for r in rows],
                                             "status": [r["status"] for r in rows]}
        for key in summary_units():
            out[key] = np.array([float(r.get(key, np.nan)) for r in rows])
        for key in summary_text_columns():
            out[key] = [str(r.get(key, "")) for r in rows]
        return out

    @staticmethod
    def _rows(runs) -> list:
        rows = []
        for _, path in runs:
            with h5py.File(path, "r") as src:
                s = src["summary"]
                rows.append({k: (s[k][0].decode() if isinstance(s[k][0], bytes) else s[k][0]) for k in s})
        return rows

    def _write_file(self, copy: bool, extras: dict | None = None) -> None:
        partial = self.path.with_name(self.path.name + ".partial")
        runs = self._run_files()
        with h5py.File(partial, "w") as f:
            a = write_header(f, complete=copy)
            a["study"], a["study_parameters"] = self.study, json.dumps(self.parameters, default=str)
            a["fingerprint"] = self.fingerprint
            a["runs_planned"] = len(self.order)     # the plan's and the runs added so far
            cfg = f.create_dataset("config", data=self.config_text, dtype=_STR)
            cfg.attrs.update(units="", description="the study's base configuration (TOML)")
            write_inputs(f, self.inputs)
            g = f.create_group("runs")
            for name, path in runs:
                if copy:
                    with h5py.File(path, "r") as src:
                        _copy_run(src["runs"][name], g, name, f)
                    reattach_dimensions(g[name])
                    g[name].attrs["label"] = self.labels.get(name, "")
                else:
                    g[name] = h5py.ExternalLink(os.path.relpath(path, self.path.parent), f"/runs/{name}")
            write_summary(f, [self._row(name, p)[0] for name, p in runs], self.labels)
            for key, series in (extras or {}).items():
                write_series(f, f"study/{key}", series)
        os.replace(partial, self.path)
        self._last_index = time.monotonic()


def _copy_run(src, runs, name: str, file) -> None:
    """Copy run group ``src`` into ``runs`` as ``name``; its input files that are the base
    configuration's (/inputs, the same SHA-256) become hard links to those, stored once."""
    dst = runs.create_group(name)
    dst.attrs.update(src.attrs)
    for key in src:
        if key != INPUTS:
            src.copy(src[key], dst, name=key)
    if INPUTS not in src:
        return
    mine = dst.create_group(INPUTS)
    mine.attrs.update(src[INPUTS].attrs)
    base = file[INPUTS] if INPUTS in file else {}
    for key, ds in src[INPUTS].items():
        if key in base and base[key].attrs.get("sha256") == ds.attrs.get("sha256"):
            mine[key] = base[key]       # a hard link: the data once in the file
        else:
            src.copy(ds, mine, name=key)
