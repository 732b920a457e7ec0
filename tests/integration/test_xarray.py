"""Results and study files open with xarray (h5netcdf engine): every axis a named dimension
with its coordinate where there is one (time, component x/y/z, bearing/wheel/body names, run),
units as attributes; bridgetrain.open_results gives the tree, summary_table a DataFrame.
Runs where the optional extra is installed (CI's wheel check installs it)."""
from __future__ import annotations

import h5py
import pytest

xr = pytest.importorskip("xarray")
pytest.importorskip("h5netcdf")
pytest.importorskip("pandas")

import bridgetrain as bt  # noqa: E402
from bridgetrain import studies  # noqa: E402


@pytest.fixture(scope="module")
def freight_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("xr") / "freight.h5"
    r = bt.run(bt.Case.from_dict({"train": {"kind": "freight", "wagons": 2}, "solver": {"end_time": 0.3},
                                  "nonlinear": {"friction": True, "clearances": True, "wheel_profile": "S1002"}}))
    assert r.ok, r.message
    r.save(path)
    return path


def _groups_with_data(path):
    out = []
    with h5py.File(path, "r") as f:
        def visit(name, obj):
            if isinstance(obj, h5py.Group) and any(isinstance(v, h5py.Dataset) for v in obj.values()):
                out.append(name)
        f.visititems(visit)
    return out


def test_freight_results_open_as_a_tree_with_named_dims_and_units(freight_file):
    tree = bt.open_results(freight_file)
    mid = tree["runs/run/bridge/midspan"].to_dataset(inherit=True)
    assert mid["displacement"].dims == ("time", "component")
    assert list(mid["component"].values) == ["x", "y", "z"]
    assert mid["displacement"].attrs["units"] == "m" and "description" in mid["displacement"].attrs
    seg = tree["runs/run/bridge/segments"].to_dataset(inherit=True)
    assert seg["rotation"].dims == ("time", "segment", "component") and seg["rotation"].attrs["units"] == "rad"
    sup = tree["runs/run/bridge/supports"].to_dataset(inherit=True)
    assert "A_left" in list(sup["bearing"].values)
    wheels = tree["runs/run/train/wheels"].to_dataset(inherit=True)
    assert wheels["normal_force"].dims == ("time", "wheel") and wheels["normal_force"].attrs["units"] == "N"
    assert str(wheels["wheel"].values[0]).startswith("w01.")
    bodies = tree["runs/run/train/bodies"].to_dataset(inherit=True)
    assert bodies["displacement"].dims == ("time", "body", "component")
    wedge = tree["runs/run/train/connections/wedge"].to_dataset(inherit=True)
    assert wedge["slip"].dims == ("time", "element")


def test_every_group_opens_alone(freight_file):
    groups = _groups_with_data(freight_file)
    assert "runs/run/train/couplers" in groups and "summary" in groups
    for group in groups:
        ds = xr.open_dataset(freight_file, engine="h5netcdf", group=group)
        for name, var in ds.data_vars.items():
            assert "units" in var.attrs, (group, name)
        ds.close()


def test_study_file_and_summary_table(tmp_path):
    path = tmp_path / "study.h5"
    case = bt.Case.from_dict({"solver": {"end_time": 0.3}})
    studies.run("resonance", case, path, {"speeds": [20.0, 25.0], "variants": ["linear"]}, workers=1, progress=False)
    tree = bt.open_results(path)
    summary = tree["summary"].to_dataset()
    assert summary["max_deflection"].dims == ("run",) and summary["max_deflection"].attrs["units"] == "m"
    assert tree["study/en1991"].to_dataset()["annex_c_factor"].dims == ("speed",)
    table = bt.summary_table(path)
    assert list(table.index) == ["linear_v072.0kmh", "linear_v090.0kmh"]
    assert table.attrs["units"]["max_deflection"] == "m" and table.attrs["units"]["speed"] == "m s-1"
    assert table["speed"].tolist() == pytest.approx([20.0, 25.0])
