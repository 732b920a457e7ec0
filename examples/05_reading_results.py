"""Reading results with h5py and with xarray.

Every results or study file is plain HDF5 (h5py reads it with units in the attributes) and, with
the extra ``bridgetrain[xarray]``, a netCDF-style tree: every axis is a named dimension
(time, component, segment, bearing and wheel names, run). The figure ``05_reading.png`` shows
the vertical bearing forces over time, taken once with h5py and once with xarray.
"""
import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import bridgetrain as bt  # noqa: E402

from _quick import QUICK  # noqa: E402

case = bt.Case.from_dict({"train": {"kind": "freight", "wagons": 1 if QUICK else 3},
                          "solver": {"end_time": 1.0 if QUICK else 0.0}})
bt.run(case).save("05_run.h5")

fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4), layout="constrained")
with h5py.File("05_run.h5", "r") as f:                     # plain h5py
    run = f["runs/run"]
    force = run["bridge/supports/force"]
    names = list(force.attrs["names"])
    for k, name in enumerate(names):
        left.plot(run["time"][()], force[:, k, 2] / 1e3, label=name)
    left.set(xlabel="time [s]", ylabel=f"vertical bearing force [k{force.attrs['units']}]", title="h5py")
    left.legend(fontsize=7)
try:
    tree = bt.open_results("05_run.h5")                     # xarray DataTree
    supports = tree["runs/run/bridge/supports"].to_dataset(inherit=True)
    supports["force"].sel(component="z").plot.line(x="time", ax=right)   # units from the file: N
    right.set(title="xarray")
    print(bt.summary_table("05_run.h5").T)
except ImportError as exc:                                   # without the extra
    right.text(0.5, 0.5, str(exc), ha="center", wrap=True)
fig.savefig("05_reading.png", dpi=120)
