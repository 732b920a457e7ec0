"""The track-bridge interaction of a simulated crossing (``tbi.load_case = "crossing"`` or
"temperature+crossing"): the train's own longitudinal wheel forces (braking, traction, the
prescribed drive) stepped through the quasi-static model of models/track_bridge.py
(force_history), so the rail's share of a braking train's force, its stresses and the deck-end
displacements come from the train rather than from EN 1991-2 6.5.3's distributed forces.

One-way coupling: the crossing is run first as usual (its bearings carry all the force: the
dynamic model has no rail); then at every output instant (at most MAX_INSTANTS, evenly strided)
each wheelset's force on the rail, reversed from the force on the wheelset,
    prescribed drive:  -train/axles/drive_force
    forces driving:    +train/brakes/force (against the motion, +x travel) - train/traction/axle_force,
acts at the axle's nominal position x_j = train/position - train/axle_positions[j] (the wheels'
millimetres of longitudinal play are below the rail mesh), and the loaded resistance covers the
train from its rear axle to its first. The longitudinal deck inertia is left out: the deck's
axial frequency (tens of Hz) is far above the brake force's rise (seconds), so quasi-static is
the UIC 774-3 treatment. The deck temperature (``tbi.deck_temperature_change``) comes first in
"temperature+crossing", as in the EN combined analysis.

Outputs (added to the crossing's): the static load cases' ``track/rail/*`` and
``bridge/supports/tbi_force`` / ``tbi_deck_end_displacement`` at the governing instant (the
largest additional rail stress, attr ``time``), ``track/rail/stress_envelope`` (rail_node,
[min, max]) over the instants, ``bridge/supports/tbi_force_history`` and
``track/rail/applied_force`` over the instants (``tbi_time``, their times in
``track/rail/instant_time``). Summary: the static cases' metrics over the
instants (the crossing's own ``max_deck_end_displacement`` is kept: it has the end rotation the
1-D model lacks); ``support_share`` / ``rail_share``: the fixed bearings' force over the train's
force on the decks (axles between 0 and the bridge's length) at the instant that force is
largest, and the rest (what the rail carries off the bridge).
"""
from __future__ import annotations

import numpy as np

from bridgetrain.catalogue import series
from bridgetrain.declarations import tbi_crossing as _declared  # noqa: F401 (this module's outputs and metrics)

MAX_INSTANTS = 1500      # instants of the crossing stepped through the model (strided evenly)


def axle_forces_on_rail(ds) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(t [s], axle x [m] (n, m), force of each axle on the rail [N, +x] (n, m)) of a crossing's
    datasets ``ds`` (module docstring)."""
    t = ds["time"].data
    x = ds["train/position"].data[:, None] - np.asarray(ds["train/axle_positions"].data, dtype=float)[None, :]
    if "train/axles/drive_force" in ds:
        rail = -ds["train/axles/drive_force"].data
    elif "train/brakes/force" in ds:
        rail = ds["train/brakes/force"].data.copy()
        if "train/traction/axle_force" in ds:
            rail = rail - ds["train/traction/axle_force"].data
    else:
        rail = np.zeros_like(x)
    if rail.shape != x.shape:
        raise ValueError(f"wheel forces {rail.shape} and axle positions {x.shape} do not match")
    return t, x, rail


def run_tbi_crossing(case, result) -> None:
    """Add the track-bridge interaction of the finished crossing in ``result`` (module docstring)."""
    from bridgetrain.models import track_bridge as tb
    from bridgetrain.tbi_run import fill_static_outputs, model_of

    model = model_of(case)
    t, x, f = axle_forces_on_rail(result.datasets)
    keep: np.ndarray | list[int] = (np.unique(np.linspace(0, t.size - 1, min(t.size, MAX_INSTANTS)).round().astype(int))
                                    if t.size else [])
    t, x, f = t[keep], x[keep], f[keep]
    extents = np.column_stack([x.min(axis=1), x.max(axis=1)]) if x.size else np.zeros((0, 2))
    d_t = float(case.config["tbi"]["deck_temperature_change"])
    combined = case.config["tbi"]["load_case"].startswith("temperature+")
    states = tb.force_history(model, x, f, extents, dT=d_t if combined else 0.0)
    low = high = governing = None
    supports, applied, errors, compression, tension = [], [], [], [], []
    worst = -1.0
    for k, out in enumerate(states):
        stress = np.asarray(out.rail_stress, dtype=float)
        low = stress if low is None else np.minimum(low, stress)
        high = stress if high is None else np.maximum(high, stress)
        supports.append(np.asarray(out.support_forces, dtype=float))
        applied.append(float(out.applied_force))
        errors.append(float(out.equilibrium_error) if out.applied_force else 0.0)
        compression.append(out.max_compression_stress)
        tension.append(out.max_tension_stress)
        peak = max(out.max_compression_stress, out.max_tension_stress)
        if peak > worst:
            worst, governing = peak, (k, out)
    ds = result.datasets
    if governing is None:
        return
    k, out = governing
    assert low is not None and high is not None     # set with governing
    fill_static_outputs(ds, out, {"time": float(t[k])})
    ds["track/rail/instant_time"] = series("track/rail/instant_time", t)
    ds["track/rail/stress_envelope"] = series("track/rail/stress_envelope", np.column_stack([low, high]))
    ds["bridge/supports/tbi_force_history"] = series("bridge/supports/tbi_force_history", np.array(supports))
    ds["track/rail/applied_force"] = series("track/rail/applied_force", np.array(applied))
    on_bridge = np.where((x >= 0.0) & (x <= model.deck_length), f, 0.0).sum(axis=1)   # the train's force on the decks
    j = int(np.argmax(np.abs(on_bridge)))
    share = float(np.sum(supports[j]) / on_bridge[j]) if on_bridge[j] else np.nan
    result.summary.update({
        "max_rail_stress_compression": float(np.max(compression)),
        "max_rail_stress_tension": float(np.max(tension)),
        # the shares of the train's own force where it is largest (the temperature's bearing force
        # is in a combined case's: the shares are for "crossing" alone)
        "support_share": share if not combined else np.nan,
        "rail_share": 1.0 - share if not combined else np.nan,
        "tbi_equilibrium_error": float(np.max(errors)),
    })
