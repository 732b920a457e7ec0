"""Sprung mass crossing a simply supported beam: VBI-2D verification set (Cantero, NTNU).

Beam L = 25 m, E = 3.5e10 Pa, I = 1.3901 m4, 18 358 kg/m; mass 5750 kg on kV = 1595 kN/m,
v = 25 m/s, undamped: published minimum midspan displacement -4.185451e-4 m at t = 0.436 s.
Published accelerating case -4.691166e-4 m at 0.414 s: in VBI-2D's verification script this is
the case "AccOn", which also has a 10 mm ramp in the road profile from L/3 to L/2 and vehicle
damping cV = 4e5 N s/m (ramp_on = damp_on = acc_on = 1), with a = 10 m/s2 from 25 m/s.

Tolerance 1 % (the issue's) on the value and 2 ms (two time steps) on its time; measured
-0.11 % and -0.36 %. The other cases (damping alone, ramp alone, acceleration alone) are checked
against vbi_modal.py, an implementation of the same coupled modal formulation (100 modes,
Newmark), which itself reproduces both published values to 3e-4.
"""
from __future__ import annotations

import numpy as np
import pytest

import bridgetrain as bt

from .vbi_modal import sprung_mass_crossing

L, EI, MB, MV, KV = 25.0, 3.5e10 * 1.3901, 18358.0, 5750.0, 1595e3
RAMP = ([0.0, L / 3, L / 2, L], [0.0, 0.0, 0.01, 0.01])


def _run(acc=0.0, ramp=None, cv=0.0):
    end = L / 25.0 if acc == 0 else (np.sqrt(25.0 ** 2 + 2 * acc * L) - 25.0) / acc
    cfg = {"bridge": {"preset": "benchmark-vbi-25"},
           "train": {"kind": "sprung-mass", "mass": MV, "stiffness": KV, "damping": cv},
           "motion": {"speed": 25.0, "acceleration": acc}, "solver": {"time_step": 1e-3, "end_time": end,
                                                                         "gravity": 9.81}}   # the benchmark's g
    if ramp:
        cfg["track"] = {"profile_x": ramp[0], "profile_z": ramp[1]}
    r = bt.run(bt.Case.from_dict(cfg))
    assert r.ok, r.message
    z = r["bridge/midspan/displacement"][:, 2]
    k = int(np.argmin(z))
    return z[k], r.time[k]


@pytest.mark.parametrize("case,published", [
    ({}, (-4.185451e-4, 0.436)),
    ({"acc": 10.0, "ramp": RAMP, "cv": 4e5}, (-4.691166e-4, 0.414)),
])
def test_published_values(case, published):
    z, t = _run(**case)
    assert z == pytest.approx(published[0], rel=0.01)
    assert t == pytest.approx(published[1], abs=2.1e-3)


def test_modal_reference_reproduces_the_published_values():
    t, z = sprung_mass_crossing(L, EI, MB, MV, KV, 0.0, 25.0, 0.0)
    assert z.min() == pytest.approx(-4.185451e-4, rel=3e-4)
    t, z = sprung_mass_crossing(L, EI, MB, MV, KV, 4e5, 25.0, 10.0, RAMP)
    assert z.min() == pytest.approx(-4.691166e-4, rel=3e-4)


@pytest.mark.parametrize("case", [{"cv": 4e5}, {"ramp": RAMP}, {"ramp": RAMP, "cv": 4e5}, {"acc": 10.0}])
def test_other_cases_against_the_modal_formulation(case):
    z, _ = _run(**case)
    acc, ramp, cv = case.get("acc", 0.0), case.get("ramp"), case.get("cv", 0.0)
    _, zr = sprung_mass_crossing(L, EI, MB, MV, KV, cv, 25.0, acc, ramp)
    assert z == pytest.approx(zr.min(), rel=0.01)
