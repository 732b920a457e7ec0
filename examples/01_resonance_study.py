"""Resonance study of a steel span, linear vs nonlinear running gear.

A 27 m steel span (preset ``steel-27``) crossed by loaded 12-132 gondolas over 40..120 km/h
plus the resonance speeds v_i = n0 D / i, once with the linear running gear and once with every
nonlinear element (friction wedges and the other dry friction, clearances, S1002 wheels). The
study file is resumable (kill it, run it again). The figure ``01_resonance.png`` shows the DAF
and the EN 1990 deck acceleration against speed for both variants, with Phi2 and the resonance
speeds; the PDF report of the study is written too.
"""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import bridgetrain as bt  # noqa: E402
from bridgetrain import figures, report, studies  # noqa: E402
from bridgetrain.hdf5io import open_results  # noqa: E402

from _quick import QUICK  # noqa: E402

case = bt.Case.from_dict({"bridge": {"preset": "steel-27"},
                          "train": {"kind": "freight", "wagons": 1 if QUICK else 10}})
options = {"variants": ["linear", "nonlinear"]}
if QUICK:
    options["speeds"] = [60 / 3.6, 80 / 3.6]
    case = case.with_changes({"solver.end_time": 0.8})
studies.run("resonance", case, "01_resonance.h5", options, workers=2, progress=not QUICK)

with open_results("01_resonance.h5") as f:
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4), layout="constrained")
    figures.daf_vs_speed(f, ax=left)
    figures.acceleration_vs_speed(f, ax=right)
    fig.savefig("01_resonance.png", dpi=120)
report.build_report("01_resonance.h5", "01_resonance.pdf")
with open_results("01_resonance.h5") as f:
    s = f["summary"]
    for run, v, daf, acc in zip(s["run"].asstr()[()], s["speed"][()], s["daf"][()], s["max_acceleration_en1990"][()]):
        print(f"{run:24s} {v * 3.6:6.1f} km/h  DAF {daf:.3f}  a_EN1990 {acc:.3f} m/s2")
