"""The HSLM study (studies/hslm.py): EN 1991-2 speed range, trains, envelope, governing values,
refusals, report pages."""
from __future__ import annotations

import numpy as np
import pytest

import bridgetrain as bt
from bridgetrain.cli import main
from bridgetrain.hdf5io import open_results
from bridgetrain.models.hslm import hslm_train
from bridgetrain.studies import hslm


def test_default_plan_is_en_1991_2_range_for_every_train():
    case = bt.Case.from_dict({"bridge": {"preset": "benchmark-hslm-15"}})
    params, specs = hslm.plan(case, {})
    speeds = np.asarray(params["speeds"]) * 3.6
    assert speeds[0] == pytest.approx(144.0) and speeds[-1] == pytest.approx(420.0)   # 1.2 x 350 included
    assert np.allclose(np.diff(speeds)[:-1], 5.0) and speeds[-2] == pytest.approx(419.0)
    assert params["trains"] == list(hslm.TRAINS) and len(specs) == 10 * speeds.size
    params, _ = hslm.plan(case, {"line_speed": 250 / 3.6})
    assert params["speeds"][-1] * 3.6 == pytest.approx(300.0)
    a7 = next(s for s in specs if s.label == "A7")
    assert a7.changes["train.axle_positions"] == list(hslm_train("A7")[0])


@pytest.mark.parametrize("args, message", [
    (["--trains", "A11"], "--trains"),
    (["--line-speed", "100"], "--line-speed"),
])
def test_bad_hslm_study_input_is_refused(tmp_path, capsys, args, message):
    out = tmp_path / "h.h5"
    assert main(["study", "hslm", "-q", "-o", str(out), *args]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err and not out.exists()


def test_small_hslm_study_envelope_and_report(tmp_path):
    out = tmp_path / "hslm.h5"
    assert main(["study", "hslm", "--set", 'bridge.preset="benchmark-hslm-15"', "--trains", "A1,A6",
                 "--speeds", "250:300:50", "--workers", "1", "-q", "-o", str(out)]) == 0
    with open_results(out) as f:
        g = f["study/hslm"]
        table = g["max_acceleration_en1990"][()]
        assert table.shape == (2, 2) and not np.allclose(table[0], table[1])     # two different trains
        assert np.allclose(g["envelope/max_acceleration_en1990"][()], table.max(axis=0))
        i, j = np.unravel_index(np.argmax(table), table.shape)
        gov = g["governing/max_acceleration_en1990"]
        assert float(gov[()]) == pytest.approx(table[i, j])
        assert gov.attrs["train"] == ["A1", "A6"][i]
        assert float(gov.attrs["speed"]) == pytest.approx(g["speeds"][j])
        s = f["summary"]
        run = [r.decode() for r in s["run"][()]].index(f"{['A1', 'A6'][i]}_v{g['speeds'][j] * 3.6:05.1f}kmh")
        assert s["max_acceleration_en1990"][run] == pytest.approx(table[i, j])
    png = tmp_path / "png"
    assert main(["report", str(out), "-o", str(tmp_path / "r.pdf"), "--png", str(png)]) == 0
    names = {p.stem.split("_", 1)[1] for p in png.glob("*.png")}
    assert {"hslm_envelope_vs_speed", "hslm_daf_envelope_vs_speed"} <= names


def test_hslm_study_keeps_the_governing_histories_only_and_the_same_results(tmp_path):
    """--histories governing (the HSLM study's default) against all: the same summary and
    /study/ results; the governing run of every /study/hslm/governing metric keeps its chosen time
    histories (the 'all' file's, kinematic ones as float32: history_selection), the other runs
    their summary only."""
    args = ["study", "hslm", "--set", 'bridge.preset="benchmark-hslm-15"', "--set", 'bridge.model="modal"', "--set", "nonlinear.friction=false",
            "--trains", "A1,A4", "--speeds", "200:300:50", "--workers", "1", "-q"]
    assert main([*args, "-o", str(tmp_path / "gov.h5")]) == 0
    assert main([*args, "--histories", "all", "-o", str(tmp_path / "all.h5")]) == 0
    with open_results(tmp_path / "gov.h5") as g, open_results(tmp_path / "all.h5") as a:
        for key in a["summary"]:
            if a["summary"][key].dtype.kind == "f":
                np.testing.assert_array_equal(g["summary"][key][()], a["summary"][key][()])
        kept = {n for n in g["runs"] if "time" in g["runs"][n]}
        assert len(g["runs"]) == 6 and set(a["runs"]) == set(g["runs"]) and 1 <= len(kept) < 6
        for metric, gov in g["study/hslm/governing"].items():
            np.testing.assert_array_equal(gov[()], a["study/hslm/governing"][metric][()])
            run = f"{gov.attrs['train']}_v{float(gov.attrs['speed']) * 3.6:05.1f}kmh"
            assert run in kept, metric
            np.testing.assert_array_equal(g["runs"][run]["bridge/midspan/displacement"][()],     # stored as float32
                                          a["runs"][run]["bridge/midspan/displacement"][()].astype(np.float32))
        for name in set(g["runs"]) - kept:
            assert g["runs"][name].attrs["histories"].startswith("summary only") and "config" in g["runs"][name]
