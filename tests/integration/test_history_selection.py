"""The time histories a study keeps of its governing runs (bridgetrain.history_selection,
``--histories governing``, the HSLM study's default): the report's run keeps what the report
draws, every other governing run its midspan histories, every governing run every dataset
without a time axis; the bridge's kinematic histories as float32; the report and the sign-off
print the same numbers as from a file with every history; ``--histories all`` and
``governing-full`` keep everything; a run stored with more than its level keeps is rewritten to
it when the study settles."""
from __future__ import annotations

import h5py
import numpy as np
import pytest

import bridgetrain as bt
from bridgetrain import history_selection as hs
from bridgetrain.catalogue import series
from bridgetrain.cli import main
from bridgetrain.hdf5io import open_results, write_results
from bridgetrain.result import Result
from bridgetrain.study_store import StudyStore

ARGS = ["study", "hslm", "--set", 'bridge.preset="benchmark-hslm-15"', "--set", 'bridge.model="modal"',
        "--set", "nonlinear.friction=false", "--trains", "A1,A4", "--speeds", "200:300:50", "--workers", "1", "-q"]


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    """The same short HSLM study (6 runs) with --histories governing (default), all and governing-full."""
    d = tmp_path_factory.mktemp("hslm")
    out = {}
    for mode in ("governing", "all", "governing-full"):
        out[mode] = d / f"{mode}.h5"
        assert main([*ARGS, *([] if mode == "governing" else ["--histories", mode]), "-o", str(out[mode])]) == 0
    return out


def _datasets(group) -> dict:
    """{path: dataset} of a run's outputs (not its configuration, input files, solver settings
    (every run keeps them) or the dimension scales of other axes than time, which the writer
    makes for the datasets it writes)."""
    found: dict = {}
    group.visititems(lambda name, obj: found.__setitem__(name, obj) if isinstance(obj, h5py.Dataset) else None)
    return {k: v for k, v in found.items() if k != "config" and not k.startswith(("inputs/", "solver/"))
            and (k == "time" or v.attrs.get("CLASS") != b"DIMENSION_SCALE")}


def _time_axis(name: str, ds) -> bool:
    dims = [d.decode() if isinstance(d, bytes) else str(d) for d in ds.attrs.get("dims", [])]
    return name == "time" or (bool(dims) and dims[0] == "time")


def test_governing_runs_keep_the_chosen_histories(files):
    """Against the file with every history: the report's run (the largest EN deck acceleration)
    keeps REPORT_HISTORIES, the other governing runs GOVERNING_HISTORIES, each every dataset
    without a time axis with the same values; the left-out ones are named in the run's
    attributes; kinematic histories of the bridge equal the float64 values rounded to float32,
    every other dataset is identical; the other runs keep their summary only."""
    with open_results(files["governing"]) as g, open_results(files["all"]) as a:
        s = g["summary"]
        names = [n.decode() for n in s["run"][()]]
        report = names[int(np.argmax(s["max_acceleration_en1990"][()]))]
        levels = {n: hs.stored_level(g["runs"][n]) for n in names}
        assert levels[report] == hs.REPORT
        assert 1 <= list(levels.values()).count(hs.GOVERNING) and hs.NONE in levels.values()
        singles = 0
        for name, level in levels.items():
            mine, full = _datasets(g["runs"][name]), _datasets(a["runs"][name])
            if level == hs.NONE:
                assert not mine and g["runs"][name].attrs["histories"].startswith("summary only")
                continue
            wanted = {k for k, ds in full.items() if not _time_axis(k, ds) or k in hs.HISTORIES[level]}
            assert set(mine) == wanted, name
            left = {k for k in full if k not in wanted}
            assert set(g["runs"][name].attrs["histories_left_out"].split(", ")) == left
            assert "bridgetrain run --from FILE RUN" in g["runs"][name].attrs["histories"]
            for key in wanted:
                if mine[key].dtype == np.float32:
                    singles += 1
                    assert key.startswith("bridge/") and mine[key].attrs["units"] in hs.KINEMATIC_UNITS
                    np.testing.assert_array_equal(mine[key][()], full[key][()].astype(np.float32))
                else:
                    np.testing.assert_array_equal(mine[key][()], full[key][()])
            extremes = full["bridge/segments/displacement"][:, :, 2]      # the envelope: min and max over time
            np.testing.assert_array_equal(mine["bridge/segments/deflection_envelope"][()],
                                          np.stack([extremes.min(axis=0), extremes.max(axis=0)], axis=1))
        assert singles >= 3
        assert {"bridge/links/moment", "bridge/segments/displacement", "bridge/supports/force"} <= set(
            _datasets(g["runs"][report]))


def test_all_and_governing_full_keep_every_history(files):
    """--histories all: every run every dataset (float64); governing-full: the governing runs
    of the default file with every dataset of the 'all' file, identical."""
    with open_results(files["all"]) as a, open_results(files["governing-full"]) as full, \
            open_results(files["governing"]) as g:
        for name in a["runs"]:
            ds = _datasets(a["runs"][name])
            assert "bridge/deck/twist" in ds and "bridge/segments/velocity" in ds
            assert all(v.dtype != np.float32 for v in ds.values()) and "histories_selection" not in a["runs"][name].attrs
        for name in g["runs"]:
            mine = _datasets(full["runs"][name])
            if hs.stored_level(g["runs"][name]) == hs.NONE:
                assert not mine
                continue
            assert set(mine) == set(_datasets(a["runs"][name])), name
            np.testing.assert_array_equal(mine["bridge/deck/twist"][()], a["runs"][name]["bridge/deck/twist"][()])


def _page_texts(path, pdf) -> dict:
    """{page kind: every text on the page (tick labels and table cells included), page and
    figure numbers taken out}."""
    import re

    import matplotlib
    matplotlib.use("Agg")
    from matplotlib.text import Text

    from bridgetrain import report
    pages: dict = {}

    def hook(fig, info):
        fig.canvas.draw()
        texts = [o.get_text() for o in fig.findobj(Text)]
        for ax in fig.axes:
            for table in ax.tables:
                texts += [c.get_text().get_text() for _, c in sorted(table.get_celld().items())]
        texts = [re.sub(r"^page \d+ of \d+$|Figure \d+: ", "", t).replace(path.name, "FILE") for t in texts if t]
        pages[info["kind"]] = texts
    report.PAGE_HOOK = hook
    try:
        report.build_report(path, pdf)
    finally:
        report.PAGE_HOOK = None
    return pages


def test_the_report_prints_the_same_numbers(files, tmp_path):
    """The report of the default file prints on every page what the report of the file with
    every history prints (the checks and sign-off tables, the bearing reactions, captions, notes,
    legends and tick labels): the float32 histories change no printed digit, and it has the same
    figures (the deflection envelope over the runs from bridge/segments/deflection_envelope)."""
    import shutil
    paths = []
    for mode in ("governing", "governing-full"):        # the same path on the pages
        (tmp_path / mode).mkdir()
        paths.append(tmp_path / mode / "study.h5")
        shutil.copy(files[mode], paths[-1])
    mine, full = (_page_texts(p, p.with_suffix(".pdf")) for p in paths)
    mine = {k: [t.replace(str(paths[0].parent), "DIR") for t in v] for k, v in mine.items()}
    full = {k: [t.replace(str(paths[1].parent), "DIR").replace("histories = governing-full", "histories = governing")
                for t in v] for k, v in full.items()}       # the study's parameters name the choice
    assert set(full) == set(mine)
    for kind in ("title", "inputs", "checks", "signoff", "midspan_deflection", "moment_envelope",
                 "deflection_envelope_all_runs", "acceleration_envelope_all_runs"):
        assert kind in mine
    # the title page: the same, but for the file's folder and creation time
    title, contents = ([t for t in pages["title"] if str(tmp_path)[:12] not in t and "Exudyn" not in t]
                       for pages in (mine, full))
    assert title == contents
    for kind in set(mine) - {"title"}:
        assert mine[kind] == full[kind], kind


def _run(name: str, d: float) -> Result:
    """A fake run of 5 steps: time, midspan displacement, a segment velocity history (left out
    at GOVERNING), a link force history (kept at REPORT) and a deck envelope (no time axis)."""
    r = Result(name, CASE.toml, 20.0)
    r.datasets["time"] = series("time", np.linspace(0.0, 0.1, 5))
    r.datasets["bridge/midspan/displacement"] = series("bridge/midspan/displacement", np.full((5, 3), -d) / 3.0)
    r.datasets["bridge/segments/velocity"] = series("bridge/segments/velocity", np.full((5, 2, 3), d) / 7.0)
    r.datasets["bridge/links/force"] = series("bridge/links/force", np.full((5, 2, 3), 1e5 * d) / 3.0)
    r.datasets["bridge/deck/acceleration_envelope"] = series("bridge/deck/acceleration_envelope", np.full(4, d / 3.0))
    r.summary = {"max_deflection": d, "max_acceleration_en1990": d}
    return r


CASE = bt.Case.from_dict({"solver": {"end_time": 0.1}})


def test_a_run_stored_with_more_than_its_level_is_rewritten(tmp_path):
    """Run files of every history (an earlier version's, or the report's run displaced by a later
    one) are rewritten when the study settles: r1, the largest, keeps REPORT_HISTORIES; r0, the
    largest of its label, GOVERNING_HISTORIES (float32 midspan, the link forces left out and
    named); every dataset without a time axis stays; the file is complete and readable."""
    labels = {"r0": "a", "r1": "b"}
    store = StudyStore(tmp_path / "s.h5", "t", {}, CASE.toml, ["r0", "r1"], labels, histories="governing")
    store.runs_dir.mkdir()
    for name, d in (("r0", 1.0), ("r1", 2.0)):
        write_results(store.runs_dir / f"{name}.h5", [_run(name, d)], CASE.toml, {"study": "t", "label": labels[name]})
    store.finish()
    with open_results(tmp_path / "s.h5") as f:
        r0, r1 = f["runs/r0"], f["runs/r1"]
        assert hs.stored_level(r0) == hs.GOVERNING and hs.stored_level(r1) == hs.REPORT
        assert set(_datasets(r0)) >= {"time", "bridge/midspan/displacement", "bridge/deck/acceleration_envelope"}
        assert "bridge/links/force" not in r0 and "bridge/segments/velocity" not in r0
        assert r0.attrs["histories_left_out"] == "bridge/links/force, bridge/segments/velocity"
        assert r1.attrs["histories_left_out"] == "bridge/segments/velocity"
        assert r0["bridge/midspan/displacement"].dtype == np.float32
        np.testing.assert_array_equal(r0["bridge/midspan/displacement"][()], np.float32(-1.0 / 3.0))
        assert r1["bridge/links/force"].dtype == np.float64
        np.testing.assert_array_equal(r1["bridge/links/force"][()], 2e5 / 3.0)
        np.testing.assert_array_equal(r0["bridge/deck/acceleration_envelope"][()], 1.0 / 3.0)
        assert r0["bridge/midspan/displacement"].dims[0][0].name == "/runs/r0/time"    # its time scale, re-attached


def test_the_report_run_displaced_keeps_a_governing_run_s_histories_at_once(tmp_path):
    """A run written as the report's run and displaced by a larger one of another label (still
    the largest of its own) is rewritten to GOVERNING_HISTORIES as soon as the larger one is
    written with its histories, not only when the study ends."""
    labels = {"r0": "a", "r1": "b"}
    store = StudyStore(tmp_path / "s.h5", "t", {}, CASE.toml, ["r0", "r1"], labels, histories="governing")
    store.runs_dir.mkdir()

    def level(name):
        with h5py.File(store.runs_dir / f"{name}.h5", "r") as f:
            return hs.stored_level(f["runs"][name])
    store.add_histories(_run("r0", 1.0))
    assert level("r0") == hs.REPORT
    store.add_histories(_run("r1", 2.0))
    assert (level("r0"), level("r1")) == (hs.GOVERNING, hs.REPORT)


def test_levels():
    """tier and report_run: the report's run is the first ok run with the largest finite metric."""
    rows = {"a": {"status": "ok", "m": 1.0}, "b": {"status": "failed", "m": 9.0}, "c": {"status": "ok", "m": 3.0},
            "d": {"status": "ok", "m": 3.0}, "e": {"status": "ok", "m": np.nan}}
    assert hs.report_run(rows, "m") == "c" and hs.report_run({}, "m") is None
    gov = {"a", "c"}
    assert [hs.tier(n, gov, "c", "governing") for n in "acd"] == [hs.GOVERNING, hs.REPORT, hs.NONE]
    assert [hs.tier(n, gov, "c", "governing-full") for n in "acd"] == [hs.FULL, hs.FULL, hs.NONE]
    assert hs.tier("d", gov, "c", "all") == hs.FULL
    assert hs.single("bridge/segments/rotation", "rad", True, hs.REPORT)
    assert not hs.single("bridge/links/force", "N", True, hs.REPORT)
    assert not hs.single("train/speed", "m s-1", True, hs.GOVERNING)
    assert not hs.single("bridge/midspan/displacement", "m", True, hs.FULL)


def test_the_study_file_does_not_depend_on_the_order_runs_finish_in(tmp_path):
    """The same three runs stored in two orders (as a process pool or a dask cluster may finish
    them) give the same study file (hdf5io.file_differences: every dataset and attribute but
    the timing ones). In the first order r0 is written as the report's run, then rewritten to a
    governing run's level when r2 displaces it (copy_selected); in the second it is written at
    that level at once. The rewrite kept the scales of the axes of the datasets it left out
    (bridge/segments/component of the segment velocities), and the two listed
    histories_left_out in different orders, before the copy took only the scales its datasets
    use and both sorted the list."""
    from bridgetrain.hdf5io import TIMING_ATTRIBUTES, file_differences

    labels = {"r0": "a", "r1": "a", "r2": "b"}
    sizes = {"r0": 2.0, "r1": 1.0, "r2": 3.0}
    paths = []
    for k, order in enumerate((["r0", "r1", "r2"], ["r2", "r1", "r0"])):
        path = tmp_path / f"s{k}.h5"
        store = StudyStore(path, "t", {}, CASE.toml, ["r0", "r1", "r2"], labels, histories="governing")
        for name in order:
            store.add(_run(name, sizes[name]))
        store.finish()
        paths.append(path)
    datasets, attributes = file_differences(*paths)
    assert datasets == [] and attributes <= TIMING_ATTRIBUTES, (datasets, attributes)
    with open_results(paths[0]) as f:
        assert hs.stored_level(f["runs/r0"]) == hs.GOVERNING and hs.stored_level(f["runs/r2"]) == hs.REPORT
        assert "bridge/segments/velocity" not in f["runs/r0"]


def test_a_tie_goes_to_the_run_planned_first_whichever_finished_first(tmp_path):
    """Two runs of one label with the same metrics: the one planned first governs (the levels'
    run order). When it finishes second it is written with its histories at once and the other
    stripped. Before, the newly finished run was ranked after the finished ones when deciding to
    write its histories, lost the tie, was written with its summary only, and came back from
    missing_histories to be run again."""
    labels = {"r0": "a", "r1": "a"}
    store = StudyStore(tmp_path / "s.h5", "t", {}, CASE.toml, ["r0", "r1"], labels, histories="governing")
    for name in ("r1", "r0"):
        store.add(_run(name, 1.0))
    assert store.missing_histories() == []
    with h5py.File(store.runs_dir / "r0.h5", "r") as f0, h5py.File(store.runs_dir / "r1.h5", "r") as f1:
        assert hs.stored_level(f0["runs/r0"]) == hs.REPORT and hs.stored_level(f1["runs/r1"]) == hs.NONE
