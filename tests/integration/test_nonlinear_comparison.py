"""Linear vs nonlinear: the R1 freight crossing with every nonlinear element on vs off.

Both runs finish; the differences in deck peak deflection, EN 1990 deck acceleration, wheel
unloading and coupler forces are printed (for the closing note and a reader of the test log).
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
    assert "train/connections/wedge/slip" in nonlinear.datasets
    assert "bridge/supports/friction_force" in nonlinear.datasets
