"""Kill tests: ``run``, ``sweep`` and ``study`` (with --workers 1 and 2) killed with SIGKILL at a
random moment (seeded) while runs are still to come, then run again with the same command: the
runs finished before the kill are in the file untouched, the resume completes with every run
exactly once, no partial file is left under a final name, and a killed ``run`` leaves no
damaged file. A pool study whose main process alone is killed (not its process group, issue 30
family 1) leaves no orphaned worker behind, and its rerun is not refused by a lock for the dead
process: it resumes without loss."""
from __future__ import annotations

import contextlib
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


def _resumed_without_loss(out, before: dict, tmp_path, runs_dir) -> None:
    """The resumed study is complete with its 6 runs, once each, all ok; the runs finished before
    the kill were kept (same finish time), and nothing is left over."""
    with h5py.File(out, "r") as f:
        assert f.attrs["complete"]
        names = list(f["summary/run"].asstr()[()])
        assert len(names) == len(set(names)) == 6 and set(f["runs"]) == set(names)
        assert all(f["runs"][n].attrs["status"] == "ok" for n in names)
        for run, finished_at in before.items():   # the runs done before the kill were kept, not redone
            assert f["runs"][run].attrs["finished_at"] == finished_at
    assert not list(tmp_path.glob("*.partial")) and not runs_dir.exists()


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
    _resumed_without_loss(out, before, tmp_path, runs_dir)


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


def _children(pid: int) -> list[int]:
    """PIDs of the processes whose parent is ``pid`` (Linux /proc)."""
    out = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except (OSError, IndexError):
            continue
        if int(fields[1]) == pid:
            out.append(int(stat.parent.name))
    return out


def _running(pid: int) -> bool:
    """The process exists and is not a zombie."""
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] != "Z"
    except (OSError, IndexError):
        return False


@pytest.mark.skipif(not Path("/proc").is_dir(), reason="the process table of Linux")
def test_pool_study_with_only_its_main_process_killed_leaves_no_orphan_and_resumes(tmp_path):
    out = tmp_path / "out.h5"
    runs_dir = tmp_path / "out.h5.runs"
    args = [*CLI, *COMMANDS["study-2"], "-o", str(out)]
    proc = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    workers = []
    try:
        deadline = time.time() + 300
        while time.time() < deadline and not (runs_dir.is_dir() and any(runs_dir.glob("*.h5"))):
            time.sleep(0.02)
        workers = _children(proc.pid)           # the pool's workers (started before the first run was stored)
        assert len(workers) >= 2, workers
        os.kill(proc.pid, signal.SIGKILL)       # the main process alone, not its process group
        proc.wait()
        before = _finished_before_kill(runs_dir)
        assert 1 <= len(before) < 6, "killed while runs were still to come"
        deadline = time.time() + 60
        while time.time() < deadline and any(_running(p) for p in workers):
            time.sleep(0.05)
        assert not [p for p in workers if _running(p)], "orphaned workers outlived the killed study"
        done = subprocess.run(args, capture_output=True, text=True, timeout=600)
        assert done.returncode == 0, done.stderr
        assert "holds" not in done.stderr and "Traceback" not in done.stderr
    finally:
        for pid in workers:
            with contextlib.suppress(OSError):
                os.kill(pid, signal.SIGKILL)
    _resumed_without_loss(out, before, tmp_path, runs_dir)
