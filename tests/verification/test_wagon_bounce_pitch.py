"""Car-body bounce and pitch frequencies of one loaded 12-132 wagon on rigid track vs hand formulas.

Hand formulas from the spring-set stiffness alone (friction elements and their viscous stand-in
off): bounce f = 1/(2 pi) sqrt(4 k_z / M), M = body + cargo + 2 bolsters (86.34 t), and pitch
f = 1/(2 pi) sqrt(2 (2 k_z) (a/2)^2 / J), a = bogie centre distance, J = pitch inertia of body
and cargo about their common COG plus the bolsters (m (a/2)^2): 2.167 Hz and 2.440 Hz.
The model adds the stiff elements in series (centre plates, axle boxes, wheel-rail contacts,
-3 %: centre plates 4.4e8 N/m in series with 1.6e7 N/m) and the spring sets' longitudinal stiffness below the COG (pitch); measured -3.2 % (bounce) and -1.9 % (pitch); the
issue's 5 % holds both. Excitation: a 5 mm, 2 m long dip in the rail that both bogies pass at
5 m/s; frequencies from the zero crossings of the free response after it.
"""
from __future__ import annotations

import math
import re
from importlib import resources

import numpy as np
import pytest

import bridgetrain as bt


def _undamped_preset(tmp_path):
    text = resources.files("bridgetrain.models").joinpath("data", "wagons", "12-132-loaded.toml").read_text()
    text = re.sub(r"^(spring_set_damping|axle_box_damping|centre_plate_damping|side_bearer_damping) = \[[^\]]*\]",
                  lambda m: f"{m.group(1)} = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]", text, flags=re.M)
    path = tmp_path / "undamped.toml"
    path.write_text(text)
    return str(path)


def _frequency(t, y):
    crossings = t[1:][np.diff(np.sign(y - y.mean())) != 0]
    return 1.0 / (2 * np.diff(crossings).mean())


def test_bounce_and_pitch_frequencies(tmp_path):
    dip = -100.0
    case = bt.Case.from_dict({
        "train": {"kind": "freight", "wagons": 1, "wagon": _undamped_preset(tmp_path)},
        "motion": {"speed": 5.0, "start_position": -120.0},
        "track": {"profile_x": [-1e4, dip - 1.0, dip, dip + 1.0, 1e4], "profile_z": [0.0, 0.0, -0.005, 0.0, 0.0]},
        "solver": {"end_time": 10.0, "time_step": 1e-3, "output_step": 0.002}})
    r = bt.run(case)
    assert r.ok, r.message
    names = list(r.datasets["train/bodies/displacement"].attrs["names"])
    body = names.index("w01.body")
    t = r.time
    free = t > (120.0 + dip + 8.65 + 1.85 + 2.0) / 5.0  # the rear axle is past the dip
    z = r["train/bodies/displacement"][free, body, 2]
    pitch = r["train/bodies/rotation"][free, body, 1]
    f_bounce, f_pitch = _frequency(t[free], z), _frequency(t[free], pitch)
    k_z, a2 = 4.0e6, 8.65 / 2
    mass = 14.39e3 + 69.5e3 + 2 * 1225
    J = 251e3 + 969e3 + 14.39e3 * (1.71 - 2.381) ** 2 + 69.5e3 * (2.52 - 2.381) ** 2 + 2 * 1225 * a2 ** 2
    assert f_bounce == pytest.approx(math.sqrt(4 * k_z / mass) / (2 * math.pi), rel=0.05)
    assert f_pitch == pytest.approx(math.sqrt(2 * 2 * k_z * a2 ** 2 / J) / (2 * math.pi), rel=0.05)
