"""Studies: one HDF5 study file, resumable, safe against kill -9 (toolbox/study_store.py)."""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import h5py
import numpy as np
import pytest

from bridgetrain.cli import main
from bridgetrain.hdf5io import open_results

CONFIG = "[solver]\nend_time = 2.0\n"
OPTS = ["--speeds", "40:90:10", "--variants", "linear", "--workers", "1", "-q"]


def _names(path):
    with open_results(path) as f:
        return [v.decode() for v in f["summary/run"][()]], bool(f.attrs["complete"])


def test_killed_study_keeps_finished_runs_and_resumes(tmp_path):
    cfg = tmp_path / "c.toml"
    cfg.write_text(CONFIG)
    out = tmp_path / "study.h5"
    runs_dir = tmp_path / "study.h5.runs"
    proc = subprocess.Popen([sys.executable, "-m", "bridgetrain.cli", "study", "resonance", str(cfg), *OPTS, "-o", str(out)],
                            start_new_session=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 120
    while time.time() < deadline and (not runs_dir.is_dir() or len(list(runs_dir.glob("*.h5"))) < 2):
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGKILL)   # kill -9 mid-way, wherever it is
    proc.wait()
    finished = {p.stem for p in runs_dir.glob("*.h5")}
    assert 2 <= len(finished) < 6
    # the study file (index) is readable, holds no partial run, and every run in it opens
    names, complete = _names(out)
    assert not complete and set(names) <= finished
    with h5py.File(out, "r") as f:
        for name in names:
            assert f["runs"][name].attrs["status"] == "ok"
    # resume: the finished runs are skipped, the rest run, the file becomes self-contained
    assert main(["study", "resonance", str(cfg), *OPTS, "-o", str(out)]) == 0
    names, complete = _names(out)
    assert complete and len(names) == 6 and not runs_dir.exists()
    assert not list(tmp_path.glob("*.partial"))
    with open_results(out) as f:
        assert f.attrs["study"] == "resonance"
        assert f["study/en1991/phi2"][()] == pytest.approx(1.077, abs=1e-3)
        # runs cut at 2 s see only part of the train: no DAF (toolbox/crossing.py), and they say why
        assert np.all(np.isnan(f["summary/daf"][()]))
        assert all(v.decode().startswith("incomplete") for v in f["summary/crossing"][()])
        assert np.all(f["summary/max_deflection"][()] > 0)
        for name in names:
            run = f["runs"][name]
            assert run.attrs["status"] == "ok" and run.attrs["label"] == "linear"
            assert "bridge/midspan/displacement" in run
    # any run reproduces from the study file alone
    again = tmp_path / "again.h5"
    assert main(["run", "--from", str(out), names[2], "-q", "-o", str(again)]) == 0
    with open_results(out) as f, open_results(again) as g:
        assert g["summary/max_deflection"][0] == pytest.approx(f["summary/max_deflection"][2], rel=1e-9)
    # the same study again: nothing to run, the file unchanged in content
    assert main(["study", "resonance", str(cfg), *OPTS, "-o", str(out)]) == 0
    assert _names(out) == (names, True)


def test_other_study_on_the_same_file_is_refused(tmp_path, capsys):
    cfg = tmp_path / "c.toml"
    cfg.write_text("[solver]\nend_time = 0.3\n")
    out = tmp_path / "s.h5"
    assert main(["study", "resonance", str(cfg), "--speeds", "60:70:10", "--variants", "linear", "--workers", "1",
                 "-q", "-o", str(out)]) == 0
    before = out.read_bytes()
    assert main(["study", "resonance", str(cfg), "--speeds", "60:80:10", "--variants", "linear", "--workers", "1",
                 "-q", "-o", str(out)]) == 2
    assert "other parameters" in capsys.readouterr().err
    assert out.read_bytes() == before
    assert main(["study", "resonanse", str(cfg), "-o", str(tmp_path / "x.h5")]) == 2
    assert not (tmp_path / "x.h5").exists()


@pytest.mark.parametrize("name, options", [("braking", {"positions": [5.0]}), ("accelerating", {"forces": [200e3]})])
def test_braking_and_accelerating_studies(tmp_path, name, options):
    import bridgetrain as bt
    from bridgetrain import studies

    # start at the span (not the freight run-in of -10 m): the brake applied at 5 m is reached in 0.6 s
    case = bt.Case.from_dict({"train": {"kind": "freight", "wagons": 1}, "motion": {"speed": "30 km/h", "start_position": 0.0},
                              "solver": {"end_time": 1.5}})
    out = tmp_path / f"{name}.h5"
    results = studies.run(name, case, out, {**options, "variants": ["linear"]}, workers=1, progress=False)
    assert all(r.ok for r in results.values()), [r.message for r in results.values()]
    with open_results(out) as f:
        run = f["runs"][f["summary/run"][0].decode()]
        speed = run["train/speed"][()]
        if name == "braking":
            assert f["study/en1991/braking_force"][()] == pytest.approx(672e3)
            assert speed[-1] < speed[0] - 0.02         # braking (cylinders still filling at 1.5 s)
            assert run["train/brakes/force"][()].max() > 0
        else:
            assert speed[-1] > speed[0] + 0.1          # accelerating
            assert run["train/traction/force"][()].max() == pytest.approx(200e3)
    from bridgetrain.report import build_report
    report = build_report(out, tmp_path / f"{name}.pdf")
    assert report["figures"][0] == "bearing_longitudinal_by_run" and "daf_vs_speed" not in report["figures"]


def test_dask_scheduler_without_dask_is_bad_input():
    from bridgetrain.errors import ConfigError
    from bridgetrain.runner import make_executor
    try:
        import dask.distributed  # noqa: F401
        pytest.skip("dask is installed")
    except ImportError:
        pass
    with pytest.raises(ConfigError, match="--scheduler.*bridgetrain\\[dask\\]"):
        make_executor(None, "tcp://127.0.0.1:8786")


def test_study_on_a_dask_cluster(tmp_path):
    """The same study through dask.distributed (optional extra; CI's wheel check installs it)."""
    distributed = pytest.importorskip("dask.distributed")
    import bridgetrain as bt
    from bridgetrain import studies

    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        case = bt.Case.from_dict({"solver": {"end_time": 0.3}})
        out = tmp_path / "dask.h5"
        results = studies.run("resonance", case, out, {"speeds": [60 / 3.6, 80 / 3.6], "variants": ["linear"]},
                              scheduler=cluster.scheduler_address, progress=False)
    assert sorted(results) == ["linear_v060.0kmh", "linear_v080.0kmh"] and all(r.ok for r in results.values())
    names, complete = _names(out)
    assert complete and names == ["linear_v060.0kmh", "linear_v080.0kmh"]


def test_a_study_on_a_dask_cluster_is_the_same_file_as_in_one_process(tmp_path):
    """Issue 29: the irregularity study (its default --histories governing) through a dask
    LocalCluster of 2 workers writes the file the single process writes: every dataset (summary,
    study statistics, the governing runs' histories) equal, the attributes but the timing ones
    too. It was not: the track's synthesis summed in OpenBLAS, whose order depends on its thread
    count (one in a dask worker), and the friction runs amplified the round-off."""
    distributed = pytest.importorskip("dask.distributed")
    import bridgetrain as bt
    from bridgetrain import studies
    from bridgetrain.hdf5io import TIMING_ATTRIBUTES, file_differences

    case = bt.Case.from_dict({"train": {"kind": "sprung-mass", "wheel_mass": 600.0},
                              "solver": {"end_time": 0.2, "time_step": 0.0004}})
    options = {"speeds": [60 / 3.6, 80 / 3.6], "realisations": 2, "variants": ["linear"], "spectrum": "FRA-4"}
    one, two = tmp_path / "one.h5", tmp_path / "dask.h5"
    studies.run("irregularity", case, one, options, workers=1, progress=False)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        studies.run("irregularity", case, two, options, scheduler=cluster.scheduler_address, progress=False)
    datasets, attributes = file_differences(one, two)
    assert datasets == [] and attributes <= TIMING_ATTRIBUTES, (datasets[:5], attributes)
    with h5py.File(two, "r") as f:
        assert f["summary/run"].shape == (4,) and any("time" in run for run in f["runs"].values())
