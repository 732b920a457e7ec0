"""Helpers of the robustness suite: the CLI in a subprocess (exit code, stdout, stderr), and a
small valid results file to damage."""
from __future__ import annotations

import contextlib
import io
import os
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np

CLI = [sys.executable, "-m", "bridgetrain.cli"]
MOVING_FORCES = str(Path(__file__).resolve().parents[1] / "data" / "moving_forces.toml")  # the fast linear case


def cli(*args, cwd=None, timeout=300, env=None):
    """(exit code, stdout, stderr) of ``bridgetrain ARGS``."""
    done = subprocess.run([*CLI, *map(str, args)], capture_output=True, text=True, cwd=cwd, timeout=timeout,
                          env={**os.environ, **(env or {})})
    return done.returncode, done.stdout, done.stderr


def assert_clean_refusal(code, out, err, *words):
    """Exit 2, one line on stderr naming ``words``, no traceback."""
    assert code == 2, (code, out, err)
    assert "Traceback" not in err and "Traceback" not in out, err
    lines = [line for line in err.strip().splitlines() if line.strip()]
    assert lines and lines[-1].startswith("bridgetrain: error:") or "usage:" in err, err
    for w in words:
        assert w in err, (w, err)


def small_results(path: Path) -> Path:
    """A finished results file of a 0.2 s moving-force run (seconds to make)."""
    import bridgetrain as bt
    result = bt.run(bt.Case.from_dict({"solver": {"end_time": 0.2}}))
    result.save(path)
    return path


def files_in(folder: Path) -> set:
    return {p.name for p in Path(folder).iterdir()}


def damage(path: Path, how: str) -> None:
    """Damage a results file in place (the deterministic cases of issue 14, item 5)."""
    with h5py.File(path, "r+") as f:
        run = next(iter(f["runs"]))
        if how == "only-format":
            for key in list(f):
                del f[key]
            for key in list(f.attrs):
                if key != "format":
                    del f.attrs[key]
        elif how == "format-version-text":
            f.attrs["format_version"] = "abc"
        elif how == "no-summary-column":
            del f["summary/max_deflection"]
        elif how == "no-run-dataset":
            del f[f"runs/{run}/bridge/midspan/displacement"]
        elif how == "no-run-group":
            del f[f"runs/{run}"]
        elif how == "no-run-config":
            del f[f"runs/{run}/config"]
        elif how == "no-root-attribute":
            del f.attrs["created"]
        elif how == "speed-as-strings":
            n = f["summary/speed"].shape[0]
            del f["summary/speed"]
            f["summary"].create_dataset("speed", data=["fast"] * n, dtype=h5py.string_dtype())
        elif how == "study-parameters-bytes":
            f.attrs["study"] = "resonance"
            f.attrs["study_parameters"] = np.void(b"\xff\x00junk")
        elif how == "no-config":
            del f["config"]
        else:
            raise ValueError(how)


def in_process(*argv) -> tuple[int, str]:
    """(exit code, stderr) of ``bridgetrain ARGV`` in this process (a traceback would raise here)."""
    from bridgetrain.cli import main
    err = io.StringIO()
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(err):
        code = main([str(a) for a in argv])
    return code, err.getvalue()


def refused(code, err, *words):
    """Exit 2 with one ``bridgetrain: error:`` line on stderr naming ``words``, no traceback."""
    assert code == 2, (code, err)
    assert "Traceback" not in err
    assert err.strip().startswith("bridgetrain: error:") and len(err.strip().splitlines()) == 1, err
    for w in words:
        assert w in err, (w, err)
