"""Kill tests: ``run``, ``sweep`` and ``study`` (with --workers 1 and 2) killed with SIGKILL at a
random moment (seeded) while runs are still to come, then run again with the same command: the
runs finished before the kill are in the file untouched, the resume completes with every run
exactly once, no partial file is left under a final name, and a killed ``run`` leaves no
damaged file."""
from __future__ import annotations

import os
import random
import signal
import subprocess
import time
from pathlib import Path

import h5py
import pytest

from tests.robustness.helpers import CLI, MOVING_FORCES

SPEEDS = ["--speeds", "40:90:10"]        # six runs
LONG = ["--set", "solver.end_time=2.0", "-q"]
COMMANDS = {
    "sweep-1": ["sweep", MOVING_FORCES, *SPEEDS, "--workers", "1", *LONG],
    "sweep-2": ["sweep", MOVING_FORCES, *SPEEDS, "--workers", "2", *LONG],
    "study-1": ["study", "resonance", MOVING_FORCES, *SPEEDS, "--variants", "linear", "--workers", "1", *LONG],
    "study-2": ["study", "resonance", MOVING_FORCES, *SPEEDS, "--variants", "linear", "--workers", "2", *LONG],
}


def _finished_before_kill(runs_dir: Path) -> dict:
    """{run name: finished_at} of the run files on disk."""
    out = {}
    for p in runs_dir.glob("*.h5"):
        with h5py.File(p, "r") as f:
            out[p.stem] = f["runs"][p.stem].attrs["finished_at"]
    return out


@pytest.mark.parametrize("name", list(COMMANDS))
def test_study_killed_while_runs_remain_then_resumed(tmp_path, name):
    rng = random.Random(f"kill-{name}")
    out = tmp_path / "out.h5"
    runs_dir = tmp_path / "out.h5.runs"
    args = [*CLI, *COMMANDS[name], "-o", str(out)]
    proc = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    deadline = time.time() + 120
    while time.time() < deadline and not (runs_dir.is_dir() and any(runs_dir.glob("*.h5"))):
        time.sleep(0.02)
    time.sleep(rng.uniform(0.0, 0.6))        # a random moment after the first run is stored
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    before = _finished_before_kill(runs_dir)
    assert 1 <= len(before) < 6, "killed while runs were still to come"
    with h5py.File(out, "r") as f:           # the index under the final name opens and is not complete
        assert f.attrs["format"] == "bridgetrain-results" and not f.attrs["complete"]
    done = subprocess.run(args, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    assert "Traceback" not in done.stderr
    with h5py.File(out, "r") as f:
        assert f.attrs["complete"]
        names = list(f["summary/run"].asstr()[()])
        assert len(names) == len(set(names)) == 6 and set(f["runs"]) == set(names)
        assert all(f["runs"][n].attrs["status"] == "ok" for n in names)
        for run, finished_at in before.items():   # the runs done before the kill were kept, not redone
            assert f["runs"][run].attrs["finished_at"] == finished_at
    assert not list(tmp_path.glob("*.partial")) and not runs_dir.exists()


@pytest.mark.parametrize("seed", [1, 2])
def test_run_killed_leaves_no_damaged_file_and_reruns(tmp_path, seed):
    rng = random.Random(seed)
    out = tmp_path / "out.h5"
    args = [*CLI, "run", "-q", "--set", 'train.kind="freight"', "--set", "train.wagons=2",
            "--set", "solver.end_time=2.0", "-o", str(out)]
    proc = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    time.sleep(rng.uniform(1.0, 4.0))
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    if out.exists():                              # only a finished file ever has the final name
        with h5py.File(out, "r") as f:
            assert f.attrs["complete"]
    done = subprocess.run(args, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    with h5py.File(out, "r") as f:
        assert f.attrs["complete"] and list(f["runs"]) == ["run"]
