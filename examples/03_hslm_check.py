"""EN 1991-2 dynamic check of a high-speed span with the HSLM trains (6.4.6).

Every HSLM-A train crosses the 15 m benchmark span over the speed range (speed sweeps, one per
train, resumable); the envelope of the EN 1990 deck acceleration over all trains is checked
against the 3.5 m/s2 limit of a ballasted deck. The figure ``03_hslm.png`` shows each train's
peak acceleration against speed and the limit. (A dedicated ``hslm`` study with a modal span is
planned: it will make the full A1-A10 envelope fast.)
"""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import bridgetrain as bt  # noqa: E402
from bridgetrain.hdf5io import open_results  # noqa: E402
from bridgetrain.sweep import sweep  # noqa: E402

from _quick import QUICK  # noqa: E402

trains = ["A1", "A5"] if QUICK else [f"A{k}" for k in range(1, 11)]
speeds = np.array([300.0, 360.0] if QUICK else np.arange(140.0, 421.0, 10.0)) / 3.6
base = bt.Case.from_dict({"bridge": {"preset": "benchmark-hslm-15"}, "train": {"kind": "hslm", "name": "A1"}})
if QUICK:
    base = base.with_changes({"solver.end_time": 0.6})
fig, ax = plt.subplots(figsize=(8, 4.5), layout="constrained")
envelope = np.zeros(speeds.size)
for name in trains:
    path = f"03_hslm_{name}.h5"
    sweep(base.with_changes({"train.name": name}), speeds, path, workers=2, progress=not QUICK)
    with open_results(path) as f:
        acc = f["summary/max_acceleration_en1990"][()]
    envelope = np.maximum(envelope, acc)
    ax.plot(speeds * 3.6, acc, marker=".", label=name)
ax.axhline(3.5, color="black", linestyle="--", label="EN 1990 A2: 3.5 m/s² (ballasted)")
ax.set(xlabel="speed [km/h]", ylabel="peak deck acceleration [m/s²]", title="HSLM-A envelope, 15 m span")
ax.legend(ncols=4, fontsize=8)
fig.savefig("03_hslm.png", dpi=120)
k = int(np.argmax(envelope))
print(f"largest deck acceleration {envelope[k]:.2f} m/s2 at {speeds[k] * 3.6:.0f} km/h: "
      f"{'passes' if envelope.max() <= 3.5 else 'FAILS'} the 3.5 m/s2 limit")
