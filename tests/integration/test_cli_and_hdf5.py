"""CLI contracts (commands, exit codes, no output on bad input) and the HDF5 layout."""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import pytest

import bridgetrain as bt
from bridgetrain.cli import main

MOVING_FORCES = str(Path(__file__).resolve().parents[1] / "data" / "moving_forces.toml")  # the fast linear case
from bridgetrain.hdf5io import ResultsWriter, open_results, write_results
from bridgetrain.simulation import run

REQUIRED = {
    "time": "s", "bridge/midspan/displacement": "m", "bridge/midspan/velocity": "m s-1",
    "bridge/midspan/acceleration": "m s-2", "bridge/segments/displacement": "m",
    "bridge/segments/rotation": "rad", "bridge/supports/force": "N", "train/position": "m",
    "train/speed": "m s-1",
}


def _toml(tmp_path, text):
    p = tmp_path / "case.toml"
    p.write_text(text)
    return str(p)


def test_run_writes_the_documented_layout(tmp_path):
    cfg = _toml(tmp_path, '[motion]\nspeed = "90 km/h"\n[solver]\nend_time = 1.0\n')
    out = tmp_path / "crossing.h5"
    assert main(["run", cfg, "-o", str(out), "-q"]) == 0
    with h5py.File(out, "r") as f:
        assert f.attrs["format"] == "bridgetrain-results" and f.attrs["format_version"] == 1
        for key in ("bridgetrain_version", "exudyn_version", "created"):
            assert f.attrs[key]
        case = bt.Case.from_toml_text(f["config"][()].decode())
        assert case.speed == pytest.approx(25.0)
        g = f["runs/run"]
        assert g.attrs["status"] == "ok" and g.attrs["wall_time"] > 0
        n = g["time"].shape[0]
        for path, unit in REQUIRED.items():
            assert g[path].attrs["units"] == unit, path
            assert g[path].shape[0] == n
        N = case.config["bridge"]["segments"]
        assert g["bridge/segments/displacement"].shape == (n, N, 3)
        assert g["bridge/supports/force"].shape == (n, 6, 3)
        assert list(g["bridge/supports/force"].attrs["names"]) == ["A_left", "A_right", "A_guide", "B_left", "B_right", "B_guide"]
        assert g["bridge/midspan/displacement"].dims[0][0] == g["time"]  # time is a dimension scale
        # the solver settings the run used (bridgetrain.solver_settings), each with its unit
        settings = case.solver
        assert g["solver/time_step"][()] == settings.time_step == 5e-4 and g["solver/time_step"].attrs["units"] == "s"
        assert g["solver/output_step"][()] == settings.output_step and g["solver/end_time"][()] == 1.0
        assert g["solver/discontinuous_tolerance"].attrs["units"] == "N"
        assert g["solver/lagged_update_interval"][()] == 2e-3

        def all_units(name, obj):
            if isinstance(obj, h5py.Dataset) and name not in ("config",) and not name.endswith("/config"):
                assert "units" in obj.attrs, name
        f.visititems(all_units)
        s = f["summary"]
        assert [v.decode() for v in s["run"][()]] == ["run"]
        assert s["speed"][0] == pytest.approx(25.0) and s["speed"].attrs["units"] == "m s-1"
        assert s["max_deflection"][0] == pytest.approx(-g["bridge/midspan/displacement"][:, 2].min())
        assert s["max_acceleration"][0] == pytest.approx(np.abs(g["bridge/deck/acceleration"][()]).max())   # along the deck
    assert not (tmp_path / "crossing.h5.partial").exists()


def test_resolved_config_reruns_exactly(tmp_path, short_case):
    r1 = run(short_case)
    r1.save(tmp_path / "a.h5")
    with open_results(tmp_path / "a.h5") as f:
        again = bt.Case.from_toml_text(f["runs/run/config"][()].decode())
    r2 = run(again)
    np.testing.assert_array_equal(r1["bridge/midspan/displacement"], r2["bridge/midspan/displacement"])


@pytest.mark.parametrize("args,fragment", [
    (["run", "--set", "bridge.lenght=30"], "did you mean 'length'"),
    (["run", "--set", "bridge.segments=1"], "bridge.segments"),
    (["run", "--set", "train.kind='hslm'", "--set", "train.name='A12'"], "train.name"),
    (["run", "--set", "solver.time_step=1.0"], "solver.time_step"),
    (["run", "missing.toml"], "readable TOML"),
    (["sweep", "--speeds", "120:40:5"], "--speeds"),
    (["sweep", "--speeds", "40:60:10", "--set", "motion.speed=-3"], "motion.speed"),
    (["run", "-o", "out.txt"], ".h5"),
    (["info", "nothing.h5"], "readable bridgetrain HDF5"),
])
def test_bad_input_exits_2_and_writes_nothing(tmp_path, monkeypatch, capsys, args, fragment):
    monkeypatch.chdir(tmp_path)
    assert main(args) == 2
    err = capsys.readouterr().err
    assert fragment in err and err.count("\n") == 1
    assert list(tmp_path.iterdir()) == []


def test_info_refuses_a_foreign_hdf5(tmp_path, capsys):
    with h5py.File(tmp_path / "other.h5", "w") as f:
        f["x"] = 1
    assert main(["info", str(tmp_path / "other.h5")]) == 2
    assert "bridgetrain results file" in capsys.readouterr().err


def test_modes_json_lists_labelled_frequencies(capsys):
    assert main(["modes", "--json", "--count", "4"]) == 0
    modes = json.loads(capsys.readouterr().out)
    labels = [m["label"] for m in modes]
    # the girder's axial mode on its substructure (bridge.pier_stiffness, 1e9 N/m) falls between
    # the first vertical and the first lateral bending mode
    assert labels[0] == "vertical bending 1" and {"lateral bending 1", "axial 1"} <= set(labels)
    # 4.0 Hz with the bearings on the axis (the preset's EI); in the bearing plane 1.8 m below
    # it on a 1e9 N/m substructure 3.86 Hz (tests/verification/test_span_frequencies.py)
    assert modes[0]["frequency"] == pytest.approx(3.86, rel=0.01)


def test_console_script_entry_point_runs(tmp_path):
    out = subprocess.run([sys.executable, "-m", "bridgetrain.cli", "keys"], capture_output=True, text=True, check=True)
    assert "bridge.EI_vertical" in out.stdout and "motion.speed" in out.stdout


def test_failed_run_is_recorded_not_lost(tmp_path, short_case, monkeypatch):
    from bridgetrain.errors import SolverError
    from bridgetrain.system import System

    calls = {"n": 0}
    real = System.solve_dynamic

    def failing(self, *args, **kw):
        calls["n"] += 1
        if calls["n"] == 2:  # the first call is the dead-load settling step
            raise SolverError("Newton did not converge", 0.42)
        return real(self, *args, **kw)

    monkeypatch.setattr(System, "solve_dynamic", failing)
    short_case = short_case.with_changes({"bridge.model": "segments"})     # Exudyn's solver (moving forces: modal)
    r = run(short_case)
    assert r.status == "failed" and "0.42" in r.message and r.time_reached == 0.42
    write_results(tmp_path / "f.h5", [r], short_case.toml)
    with open_results(tmp_path / "f.h5") as f:
        assert f["runs/run"].attrs["status"] == "failed"
        assert f["summary/status"][0].decode() == "failed"


def test_interrupted_writer_keeps_finished_runs(tmp_path, short_case):
    r = run(short_case)
    with pytest.raises(KeyboardInterrupt):
        with ResultsWriter(tmp_path / "s.h5", short_case.toml) as w:
            w.add(r)
            raise KeyboardInterrupt
    with open_results(tmp_path / "s.h5") as f:
        assert not f.attrs["complete"]
        assert "run" in f["runs"] and f["summary/run"].shape == (1,)


def test_run_from_a_results_file_reproduces_the_run(tmp_path):
    first = tmp_path / "a.h5"
    assert main(["run", MOVING_FORCES, "--set", "solver.end_time=0.5", "--set", 'motion.speed="70 km/h"', "-o", str(first),
                 "-q"]) == 0
    again = tmp_path / "b.h5"
    assert main(["run", "--from", str(first), "run", "-o", str(again), "-q"]) == 0
    with h5py.File(first) as f, h5py.File(again) as g:
        np.testing.assert_array_equal(f["runs/run/bridge/midspan/displacement"][()], g["runs/run/bridge/midspan/displacement"][()])
        assert f["runs/run/config"][()] == g["runs/run/config"][()]
    assert main(["run", "--from", str(first), "nope", "-o", str(tmp_path / "c.h5"), "-q"]) == 2


def test_version_and_info_json(tmp_path, short_case, capsys):
    import json

    from bridgetrain._version import __version__
    with pytest.raises(SystemExit) as exc:
        main(["--version"])
    assert exc.value.code == 0 and __version__ in capsys.readouterr().out
    path = tmp_path / "j.h5"
    run(short_case).save(path)
    assert main(["info", "--json", str(path)]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["attributes"]["format"] == "bridgetrain-results"
    assert data["runs"][0]["run"] == "run" and data["runs"][0]["max_deflection"] > 0
    assert data["units"]["max_deflection"] == "m"
