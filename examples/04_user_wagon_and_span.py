"""Your own wagon and span from TOML files.

A user wagon file is the shipped loaded gondola with a heavier payload (the schema checks every
table and key: a missing or wrong one is one line naming the file, table and key, exit 2), and
the span is given by its own keys on top of a preset. The case is validated before anything
runs (``bridgetrain check`` does the same from the command line); the run's deck deflection
over time is plotted in ``04_user_case.png``.
"""
import tomllib
from importlib import resources
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import bridgetrain as bt  # noqa: E402

from _quick import QUICK  # noqa: E402

shipped = resources.files("bridgetrain.models").joinpath("data", "wagons", "12-132-loaded.toml").read_text()
wagon = tomllib.loads(shipped)
text = shipped.replace("mass = 69.5e3                    # kg, C: RTH_12132 payload",
                       "mass = 75.0e3                    # kg, my heavier payload")
text = text.replace("gross_mass = 93.5e3", "gross_mass = 99.0e3")
Path("my_wagon.toml").write_text(text)

Path("my_case.toml").write_text(f"""
[bridge]
preset = "steel-composite-33.6"
length = 30.0                 # m
EI_vertical = 7.5e10          # N m2
damping_ratio = 0.01

[train]
kind = "freight"
wagon = "my_wagon.toml"
wagons = {1 if QUICK else 5}

[motion]
speed = "70 km/h"
{"[solver]" + chr(10) + "end_time = 1.0" if QUICK else ""}
""")
case = bt.Case.from_toml("my_case.toml")
print(f"span {case.span.length} m, {len(case.axle_loads)} axles of {case.axle_loads[0] / 1e3:.0f} kN")
result = bt.run(case)
z = result["bridge/midspan/displacement"][:, 2]
fig, ax = plt.subplots(figsize=(8, 4), layout="constrained")
ax.plot(result.time, z * 1e3)
ax.set(xlabel="time [s]", ylabel="midspan deflection [mm]", title="User wagon on a user span")
fig.savefig("04_user_case.png", dpi=120)
print({k: round(v, 6) for k, v in result.summary.items() if k in ("max_deflection", "daf", "max_wheel_unloading")})
