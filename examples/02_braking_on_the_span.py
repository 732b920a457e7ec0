"""A freight train braking on the span: bearing and coupler forces against the EN braking force.

Force-driven longitudinal dynamics: the brakes are applied with the first axle before the span,
at its entry and at midspan; the brake forces act at the wheel-rail contacts and, reversed, on
the span, so the bearings carry them. Both variants run (with coupler slack and draft gear in
the nonlinear one). The figure ``02_braking.png`` shows the sum of the longitudinal bearing
forces of the governing run against the EN 1991-2 braking force 20 kN/m x L and the coupler
forces along the train.
"""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import bridgetrain as bt  # noqa: E402
from bridgetrain import en1991, figures, studies  # noqa: E402
from bridgetrain.hdf5io import open_results  # noqa: E402

from _quick import QUICK  # noqa: E402

case = bt.Case.from_dict({"train": {"kind": "freight", "wagons": 2 if QUICK else 10},
                          "motion": {"speed": "60 km/h"}})
options = {"positions": [0.0] if QUICK else None, "variants": ["linear"] if QUICK else ["linear", "nonlinear"]}
if QUICK:
    case = case.with_changes({"solver.end_time": 1.0})
studies.run("braking", case, "02_braking.h5", options, workers=1 if QUICK else 2, progress=not QUICK)

with open_results("02_braking.h5") as f:
    s = f["summary"]
    k = int(np.argmax(s["max_bearing_longitudinal"][()]))
    run = f["runs"][s["run"].asstr()[k]]
    en = en1991.braking_force(case.span.length)
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4), layout="constrained")
    figures.bearing_longitudinal(run, ax=left, en_force=en)
    figures.coupler_forces(run, ax=right)
    fig.savefig("02_braking.png", dpi=120)
    print(f"governing run {s['run'].asstr()[k]}: peak longitudinal bearing force "
          f"{s['max_bearing_longitudinal'][k] / 1e3:.0f} kN against EN {en / 1e3:.0f} kN")
