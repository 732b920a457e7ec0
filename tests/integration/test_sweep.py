"""Speed sweep through a process pool: one file with every run and the summary in speed order."""
from __future__ import annotations

import numpy as np
import pytest

from bridgetrain.cli import main
from bridgetrain.hdf5io import open_results
from bridgetrain.sweep import parse_speeds_kmh, run_name


def test_parse_speeds_includes_stop():
    np.testing.assert_allclose(parse_speeds_kmh("40:60:10") * 3.6, [40, 50, 60])
    assert run_name(80 / 3.6) == "v080.0kmh"


def test_sweep_cli_with_two_workers(tmp_path):
    cfg = tmp_path / "c.toml"
    cfg.write_text("[solver]\nend_time = 0.5\n")
    out = tmp_path / "sweep.h5"
    assert main(["sweep", str(cfg), "--speeds", "60:100:20", "--workers", "2", "-o", str(out), "-q"]) == 0
    with open_results(out) as f:
        names = [v.decode() for v in f["summary/run"][()]]
        assert names == ["v060.0kmh", "v080.0kmh", "v100.0kmh"]
        np.testing.assert_allclose(f["summary/speed"][()] * 3.6, [60, 80, 100])
        for name in names:
            g = f["runs"][name]
            assert g.attrs["status"] == "ok"
            assert g["train/speed"][0] == pytest.approx(g.attrs["speed"])
        assert f.attrs["complete"]
