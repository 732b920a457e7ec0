"""The worked examples (examples/) run in their shortened form (BRIDGETRAIN_EXAMPLES_QUICK=1:
fewer speeds, wagons and seconds), each in a fresh folder, and make the figure they promise,
so they never rot. Skipped where the examples folder is not there."""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
FIGURES = {"01_resonance_study.py": "01_resonance.png", "02_braking_on_the_span.py": "02_braking.png",
           "03_hslm_check.py": "03_hslm.png", "04_user_wagon_and_span.py": "04_user_case.png",
           "05_reading_results.py": "05_reading.png"}


@pytest.mark.skipif(not EXAMPLES.is_dir(), reason="no examples folder here")
@pytest.mark.parametrize("script", sorted(FIGURES))
def test_example_runs_and_makes_its_figure(tmp_path, script):
    env = {**os.environ, "BRIDGETRAIN_EXAMPLES_QUICK": "1", "MPLBACKEND": "Agg"}
    done = subprocess.run([sys.executable, str(EXAMPLES / script)], cwd=tmp_path, env=env, capture_output=True,
                          text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-2000:]
    assert (tmp_path / FIGURES[script]).stat().st_size > 10_000
    assert "Traceback" not in done.stderr
