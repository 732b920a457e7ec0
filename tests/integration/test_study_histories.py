"""A study that keeps the time histories of its governing runs only (--histories governing):
every run is on disk at once, the runs governing so far (for every metric the run with its
largest value, per label the largest governing metric) with their histories, the others with
their summary, and a run displaced is stripped to its summary at once: nothing is held in memory
(issue 29); after a kill of an earlier version (which held the governing runs' histories until
the end) the governing runs whose histories were lost are named (to run again) and full files
that no longer govern are stripped; the finished file's summary is the same as with every
history kept; a resumed study refuses another choice."""
from __future__ import annotations

import h5py
import numpy as np
import pytest

import bridgetrain as bt
from bridgetrain import runner, studies
from bridgetrain.catalogue import series
from bridgetrain.errors import ConfigError
from bridgetrain.hdf5io import SUMMARY_ONLY
from bridgetrain.result import Result
from bridgetrain.runner import RunSpec, run_study
from bridgetrain.study_store import StudyStore

CASE = bt.Case.from_dict({"solver": {"end_time": 0.1}})
# deflection peaks at r2, acceleration at r4, EN acceleration of label "b" at r3 (label "a": r2)
VALUES = {"r0": (1.0, 0.2, 0.1), "r1": (2.0, 0.1, 0.3), "r2": (5.0, 0.3, 0.4), "r3": (3.0, 0.2, 0.2),
          "r4": (4.0, 0.9, 0.1)}
LABELS = {"r0": "a", "r1": "a", "r2": "a", "r3": "b", "r4": "b"}


def fake(name: str) -> Result:
    d, a, en = VALUES[name]
    r = Result(name, CASE.toml, 20.0)
    r.datasets["time"] = series("time", np.linspace(0.0, 0.1, 5))
    r.datasets["bridge/midspan/displacement"] = series("bridge/midspan/displacement", np.full((5, 3), -d))
    r.summary = {"max_deflection": d, "max_acceleration": a, "max_acceleration_en1990": en}
    r.solver_settings = CASE.solver.datasets()
    return r


def kept_on_disk(store: StudyStore) -> set:
    out = set()
    for name, path in store._run_files():
        with h5py.File(path, "r") as f:
            run = f["runs"][name]
            has = "time" in run
            assert has == (run.attrs.get("histories", "") != SUMMARY_ONLY)
            assert "config" in run and f["summary/max_deflection"].shape == (1,)
            assert run["solver/time_step"][()] == CASE.solver.time_step     # with or without the histories
            out |= {name} if has else set()
    return out


def test_the_governing_runs_and_only_they_keep_histories(tmp_path):
    names = list(VALUES)
    store = StudyStore(tmp_path / "s.h5", "t", {}, CASE.toml, names, LABELS, histories="governing")
    expected_after = [{"r0"}, {"r1", "r0"}, {"r2"}, {"r2", "r3"}, {"r2", "r3", "r4"}]
    # r0: every max; r1: deflection and EN (label a), r0 still the acceleration; r2 displaces both;
    # r3: label b's EN; r4: the acceleration, while r3 keeps label b's EN (0.2 > 0.1)
    for name, want in zip(names, expected_after):
        store.add(fake(name))
        assert kept_on_disk(store) == want, name        # on disk at once: the governing with their histories
        assert not hasattr(store, "_held")              # and nothing held in memory
    store.finish()
    with h5py.File(tmp_path / "s.h5", "r") as f:
        assert {n for n in f["runs"] if "time" in f["runs"][n]} == {"r2", "r3", "r4"}
        np.testing.assert_array_equal(f["summary/max_deflection"][()], [v[0] for v in VALUES.values()])
        assert f["runs/r2/bridge/midspan/displacement"][0, 2] == -5.0
        assert f["runs/r1"].attrs["histories"] == SUMMARY_ONLY and f["runs/r1"].attrs["status"] == "ok"


def test_a_kill_leaves_the_governing_histories_on_disk(tmp_path):
    names = list(VALUES)
    first = StudyStore(tmp_path / "s.h5", "t", {}, CASE.toml, names, LABELS, histories="governing")
    for name in ("r0", "r1", "r2"):
        first.add(fake(name))           # then killed: no finish
    assert kept_on_disk(first) == {"r2"}
    second = StudyStore(tmp_path / "s.h5", "t", {}, CASE.toml, names, LABELS, histories="governing")
    assert second.finished() == {"r0", "r1", "r2"} and second.missing_histories() == []
    second._write_run(second.runs_dir / "r0.h5", fake("r0"), True)   # a kill between a write and the strips
    second.add(fake("r3"))
    assert kept_on_disk(second) == {"r2", "r3"}       # the stale full file stripped with the next run
    second.add(fake("r4"))
    second.finish()
    with h5py.File(tmp_path / "s.h5", "r") as f:
        assert f.attrs["complete"] and {n for n in f["runs"] if "time" in f["runs"][n]} == {"r2", "r3", "r4"}


def test_a_file_of_an_earlier_version_names_its_lost_histories_and_loses_stale_ones(tmp_path):
    # an earlier version held the governing runs' Results until the end: a kill lost them
    names = list(VALUES)
    first = StudyStore(tmp_path / "s.h5", "t", {}, CASE.toml, names, LABELS, histories="governing")
    first.runs_dir.mkdir()
    for name, full in (("r0", True), ("r1", True), ("r2", False)):    # r0, r1 written by a Ctrl-C, r2 lost
        first._write_run(first.runs_dir / f"{name}.h5", fake(name), full)
    second = StudyStore(tmp_path / "s.h5", "t", {}, CASE.toml, names, LABELS, histories="governing")
    assert second.finished() == {"r0", "r1", "r2"} and second.missing_histories() == ["r2"]
    second.add(fake("r3"))
    second.add(fake("r4"))
    assert second.missing_histories() == ["r2"]
    second.add_histories(fake("r2"))                  # the runner's rerun
    assert second.missing_histories() == []
    second.finish()
    with h5py.File(tmp_path / "s.h5", "r") as f:      # r0, r1 no longer govern: stripped
        assert f.attrs["complete"] and {n for n in f["runs"] if "time" in f["runs"][n]} == {"r2", "r3", "r4"}


def test_all_keeps_every_history(tmp_path):
    store = StudyStore(tmp_path / "s.h5", "t", {}, CASE.toml, list(VALUES), LABELS)
    for name in VALUES:
        store.add(fake(name))
    assert kept_on_disk(store) == set(VALUES)


def test_a_bad_choice_is_refused_before_anything(tmp_path):
    with pytest.raises(ConfigError, match="--histories"):
        studies.run("resonance", CASE, tmp_path / "x.h5", {"speeds": [20.0]}, histories="some")
    assert not list(tmp_path.iterdir())


def test_a_resumed_study_keeps_its_choice(tmp_path, monkeypatch):
    def execute(spec):
        _, s, _ = spec
        return fake(s.name)
    monkeypatch.setattr(runner, "execute", execute)
    specs = [RunSpec(n, LABELS[n], {"motion.speed": 20.0 + k}) for k, n in enumerate(VALUES)]
    results = run_study("t", {"histories": "governing"}, CASE, specs, tmp_path / "s.h5", workers=1, progress=False,
                        histories="governing")
    assert all(not r.datasets for r in results.values())     # summaries only in memory
    with pytest.raises(ConfigError, match="other parameters"):
        run_study("t", {}, CASE, specs, tmp_path / "s.h5", workers=1, progress=False)


def test_the_runner_runs_the_lost_governing_runs_again(tmp_path, monkeypatch):
    calls = []

    def execute(spec):
        calls.append(spec[1].name)
        return fake(spec[1].name)
    monkeypatch.setattr(runner, "execute", execute)
    specs = [RunSpec(n, LABELS[n], {}) for n in VALUES]
    path = tmp_path / "s.h5"
    killed = StudyStore(path, "t", {"histories": "governing"}, CASE.toml, list(VALUES), LABELS, histories="governing")
    killed.start()
    killed.runs_dir.mkdir()
    for name in ("r0", "r1", "r2"):      # an earlier version killed after three runs: r2's held histories lost
        killed._write_run(killed.runs_dir / f"{name}.h5", fake(name), False)
    run_study("t", {"histories": "governing"}, CASE, specs, path, workers=1, progress=False, histories="governing")
    assert calls == ["r3", "r4", "r2"]   # the two left, then r2 again for its histories
    with h5py.File(path, "r") as f:
        assert f.attrs["complete"] and {n for n in f["runs"] if "time" in f["runs"][n]} == {"r2", "r3", "r4"}


@pytest.mark.parametrize("histories", ["all", "governing"])
def test_the_parent_holds_the_histories_of_the_run_it_stores_only(tmp_path, monkeypatch, histories):
    """Issue 29: the study's memory does not grow with its runs (the governing runs' Results,
    170 MB each for R1, were held until the study ended): when a run is stored, no earlier
    run's Result is alive, and none is when the study ends."""
    import gc
    import weakref
    made: list = []

    def execute(spec):
        r = fake(spec[1].name)
        made.append(weakref.ref(r))
        return r
    add = StudyStore.add

    def add_checked(self, result):
        gc.collect()
        assert [ref() for ref in made if ref() is not None] == [result]
        add(self, result)
    monkeypatch.setattr(runner, "execute", execute)
    monkeypatch.setattr(StudyStore, "add", add_checked)
    specs = [RunSpec(n, LABELS[n], {}) for n in VALUES]     # the fakes' configuration is the planned one
    run_study("t", {}, CASE, specs, tmp_path / "s.h5", workers=1, progress=False, histories=histories)
    gc.collect()
    assert len(made) == len(VALUES) and all(ref() is None for ref in made)
    with h5py.File(tmp_path / "s.h5", "r") as f:
        kept = {n for n in f["runs"] if "time" in f["runs"][n]}
    assert kept == (set(VALUES) if histories == "all" else {"r2", "r3", "r4"})
