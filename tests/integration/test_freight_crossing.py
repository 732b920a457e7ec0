"""R1 crossing: ten loaded 12-132 wagons over the default 33.6 m span at 80 km/h, to the end.

Checked: the run finishes; every output of the train layout is present with units and names;
deck DAF against the static deflection of the same axle loads (Euler-Bernoulli influence line,
computed here) lies between 1 and the EN 1991-2 dynamic factor Phi2 of the span (1.077, a
bound for real trains at 80 km/h on this span); wheel unloading dQ/Q < 0.3 on a smooth track;
couplers carry almost nothing at constant speed; the figures are printed for the closing note.
"""
from __future__ import annotations

import numpy as np
import pytest

import bridgetrain as bt


@pytest.fixture(scope="module")
def r1():
    case = bt.Case.from_dict({"train": {"kind": "freight", "wagons": 10, "wagon": "12-132-loaded"},
                              "motion": {"speed": "80 km/h"}})
    return case, bt.run(case)


def test_r1_runs_to_the_end_and_reports(r1):
    case, r = r1
    assert r.ok, r.message
    assert r.time[-1] == pytest.approx(case.end_time(), abs=2e-3)
    p = case.span
    x = np.linspace(-case.axle_positions[-1], p.length, 4000)
    xa = x[:, None] - case.axle_positions[None, :]
    xa_m = np.where(xa <= p.length / 2, xa, p.length - xa)
    infl = np.where((xa >= 0) & (xa <= p.length), xa_m * (3 * p.length ** 2 - 4 * xa_m ** 2) / (48 * p.EI_vertical), 0.0)
    static = (infl * case.axle_loads[None, :]).sum(axis=1).max()
    daf = r.summary["max_deflection"] / static
    print(f"\nR1: DAF {daf:.4f} (static {static * 1e3:.3f} mm, dynamic {r.summary['max_deflection'] * 1e3:.3f} mm), "
          f"max deck acceleration {r.summary['max_acceleration_en1990']:.3f} m/s2 (EN 1990 range), "
          f"{r.summary['max_acceleration']:.3f} m/s2 raw, max dQ/Q {r.summary['max_wheel_unloading']:.3f}, "
          f"wall {r.wall_time:.1f} s for {case.end_time():.2f} s, {r.solver_stats}")
    assert 1.0 < daf < 1.077
    assert 0.0 < r.summary["max_wheel_unloading"] < 0.3
    assert r.summary["max_acceleration_en1990"] < 3.5


def test_r1_outputs_follow_the_layout(r1):
    case, r = r1
    n = r.time.size
    n_bodies = 10 * 12
    assert r["train/bodies/displacement"].shape == (n, n_bodies, 3)
    names = list(r.datasets["train/bodies/displacement"].attrs["names"])
    for name in ("w03.bogie2.sideframe_left", "w03.body", "w03.cargo", "w03.ws4"):
        assert name in names
    assert r["train/wheels/normal_force"].shape == (n, 80)
    assert r["train/wheels/lift"].shape == (n, 80) and r["train/wheels/lift"].max() == 0.0
    assert r["train/couplers/force"].shape == (n, 9)
    assert np.abs(r["train/couplers/force"]).max() < 0.02 * 93.5e3 * 9.81
    for kind, count in (("spring_set", 40), ("axle_box", 80), ("centre_plate", 20), ("side_bearer", 40), ("cargo", 10)):
        f = r[f"train/connections/{kind}/force"]
        assert f.shape == (n, count, 3), kind
        assert r.datasets[f"train/connections/{kind}/moment"].units == "N m"
    # vertical spring-set forces carry body + cargo + bolster weight at the static state
    fz = r["train/connections/spring_set/force"][0, :, 2].sum()
    assert fz == pytest.approx(10 * (14.39e3 + 69.5e3 + 2 * 1225) * 9.81, rel=0.02)
