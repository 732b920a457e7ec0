"""Linear vs nonlinear: the R1 freight crossing with every nonlinear element on vs off.

Both runs finish; the differences in deck peak deflection, EN 1990 deck acceleration, wheel
unloading and coupler forces are printed (for the closing note and a reader of the test log)
and bounded by what the physics says (the exact values are pinned by
tests/verification/test_refactor_regression.py).
The speed requirement (nonlinear within 2x the linear wall time) is measured in
bench/bench_nonlinear.py, not asserted here: timings in tests depend on the machine's load.
"""
from __future__ import annotations

import pytest

import bridgetrain as bt


def test_nonlinear_vs_linear_r1():
    base = {"train": {"kind": "freight", "wagons": 10}, "motion": {"speed": "80 km/h"}}
    linear = bt.run(bt.Case.from_dict(base))
    nonlinear = bt.run(bt.Case.from_dict({**base, "nonlinear": {"friction": True, "clearances": True,
                                                                 "wheel_profile": "S1002"}}))
    assert linear.ok and nonlinear.ok, (linear.message, nonlinear.message)
    lines = []
    for key in ("max_deflection", "max_acceleration_en1990", "max_wheel_unloading"):
        a, b = linear.summary[key], nonlinear.summary[key]
        lines.append(f"{key}: linear {a:.5g}, nonlinear {b:.5g} ({b / a - 1:+.1%})")
    cl, cn = abs(linear["train/couplers/force"]).max(), abs(nonlinear["train/couplers/force"]).max()
    lines.append(f"max coupler force: linear {cl:.0f} N, nonlinear {cn:.0f} N")
    lines.append(f"wall time: linear {linear.wall_time:.1f} s, nonlinear {nonlinear.wall_time:.1f} s "
                 f"(ratio {nonlinear.wall_time / linear.wall_time:.2f})")
    print("\nR1 linear vs nonlinear:\n  " + "\n  ".join(lines))
    # the deck peak is governed by the axle loads: nonlinear elements in the running gear change it little
    assert nonlinear.summary["max_deflection"] == pytest.approx(linear.summary["max_deflection"], rel=0.05)
    # on smooth track the friction wedges stick: the bogie's secondary path is then stiffer than the
    # linear spring-damper stand-in and passes more of the 30-40 Hz content to the deck (measured +86 %);
    # below +20 % the wedges no longer stick (or the stand-in changed): look before relaxing the bound
    ratio = nonlinear.summary["max_acceleration_en1990"] / linear.summary["max_acceleration_en1990"]
    assert 1.2 < ratio < 3.0, ratio
    # wheel unloading on a smooth track: the profile law's varying contact geometry and the clearances
    # add load variation, the stuck wedges' stiffer suspension takes some away (measured +20 %; the
    # -22 % measured before the rail-point fix compared with a linear dQ/Q biased +31 % by the
    # rail points lagging v h behind the wheels): outside 0.8..1.6 one of them changed, look first
    ratio = nonlinear.summary["max_wheel_unloading"] / linear.summary["max_wheel_unloading"]
    assert 0.8 < ratio < 1.6, ratio
    # no running resistance is modelled: at constant speed the wagons behind the driven first one
    # coast inside the coupler slack, so the slack couplers stay unloaded (the linear ones carry
    # the small oscillations of the train, some kN)
    assert cn <= 0.1 * cl, (cl, cn)
    assert "train/connections/wedge/slip" in nonlinear.datasets
    assert "bridge/supports/friction_force" in nonlinear.datasets


def test_user_wheel_file_on_r65_rails_runs_like_analytic_s1002(tmp_path):
    """The profile options reach the train: a user wheel file (S1002 sampled every 1 mm) on R65
    rails canted 1:20 gives the analytic S1002's deck peak within 0.5 % and wheel unloading
    within 0.02 (the contact tables agree on the tread to 0.03 mm, test_rail_profiles.py)."""
    import numpy as np

    from bridgetrain.nonlinear.profiles import s1002

    s = np.arange(-70.0, 60.001, 1.0)
    path = tmp_path / "wheel.txt"
    np.savetxt(path, np.column_stack([s, s1002(s)]))
    base = {"train": {"kind": "freight", "wagons": 1}, "motion": {"speed": "60 km/h"}}
    rail = {"rail_profile": "R65", "rail_inclination": "1:20"}
    analytic = bt.run(bt.Case.from_dict({**base, "nonlinear": {"wheel_profile": "S1002", **rail}}))
    user = bt.run(bt.Case.from_dict({**base, "nonlinear": {"wheel_profile": "file", "wheel_profile_file": str(path), **rail}}))
    assert analytic.ok and user.ok, (analytic.message, user.message)
    assert user.summary["max_deflection"] == pytest.approx(analytic.summary["max_deflection"], rel=5e-3)
    assert user.summary["max_wheel_unloading"] == pytest.approx(analytic.summary["max_wheel_unloading"], abs=0.02)
