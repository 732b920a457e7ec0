"""A track-bridge interaction run (``tbi.load_case``): the case's bridge and track as the
quasi-static longitudinal model of models/track_bridge.py (UIC 774-3 / EN 1991-2 6.5.4), one
load case, its outputs and summary metrics in a Result like a crossing's.

From the case: the spans (``bridge.spans`` or ``bridge.length``; a continuous girder is one deck
of its whole length, simply supported spans one deck each), each deck's fixed bearing line as
the dynamic model has it (``bridge.supports``' fixed lines, models/supports.py fixed_ends), the
deck's EA (``bridge.EA``), each fixed bearing line's longitudinal stiffness
``bridge.bearing_stiffness_longitudinal`` in series with its substructure's (``bridge.supports``
stiffness, else ``bridge.pier_stiffness``; both 0: RIGID_SUPPORT), the rail section (``track.rail_section``),
the rail temperature change (``track.rail_temperature_change``) and the [tbi] keys. The braking
and traction forces are EN 1991-2 6.5.3's: 20 kN/m up to 6000 kN and 33 kN/m up to 1000 kN over
``tbi.loaded_length`` (default the bridge) from the bridge start, as the train's forces on the
rail for travel in +x: a braking train pushes the rail forward (+x), a pulling one backward (-x).

Outputs (no time axis; ``time`` is the single instant 0): ``track/rail/x``,
``track/rail/axial_force``, ``track/rail/stress_additional``, ``track/rail/displacement``,
``track/rail/relative_displacement``, ``bridge/supports/tbi_force`` (each fixed bearing line),
``bridge/supports/tbi_deck_end_displacement`` (each deck end: relative to the abutment or the
next deck). Summary: ``max_rail_stress_compression``, ``max_rail_stress_tension`` [Pa],
``max_deck_end_displacement`` [m] (the largest relative deck-end displacement: EN 1991-2
6.5.4.5.2(1) for braking and traction), ``support_share`` and ``rail_share`` [-] of the train's
force taken by the fixed bearings and by the rail beyond the bridge (braking or traction alone;
NaN otherwise), ``tbi_equilibrium_error``.
"""
from __future__ import annotations

import time as _time

import numpy as np

from bridgetrain.catalogue import series
from bridgetrain.declarations import tbi_run as _declared  # noqa: F401 (this module's outputs and metrics)

RIGID_SUPPORT = 1.0e14      # N/m: a fixed bearing line with no elastic part (1e5 x a stiff pier)


LOAD_CASES = ("temperature", "braking", "traction", "temperature+braking", "temperature+traction")
CROSSING_CASES = ("crossing", "temperature+crossing")     # the crossing's own wheel forces (toolbox/tbi_crossing.py)


def model_of(case):
    """The TrackBridge of the case's bridge and track (module docstring)."""
    from bridgetrain.models.supports import fixed_ends, line_stiffness
    from bridgetrain.models.track_bridge import TrackBridge
    from bridgetrain.nonlinear.contact_compliance import in_series

    b, t = case.config["bridge"], case.config["tbi"]
    p = case.span
    spans = list(p.span_lengths())
    lines = p.support_positions()
    ends = fixed_ends(p.supports, len(spans), p.continuous)      # {(line, girder)}: one per girder (validated)
    if len(spans) > 1 and p.continuous:
        (line, _), = ends
        spans, fixed = [float(sum(spans))], [float(lines[line])]
        k = [in_series(b["bearing_stiffness_longitudinal"], line_stiffness(p, line)) or RIGID_SUPPORT]
    else:
        line_of = {girder: line for line, girder in ends}
        fixed = ["left" if line_of[g] == g else "right" for g in range(len(spans))]
        k = [in_series(b["bearing_stiffness_longitudinal"], line_stiffness(p, line_of[g])) or RIGID_SUPPORT
             for g in range(len(spans))]
    track = t["track_resistance"].replace("-", "_")
    return TrackBridge(spans=tuple(spans), ea_deck=float(b["EA"]), k_support=tuple(k), fixed_bearing=tuple(fixed),
                       rail=case.config["track"]["rail_section"], track=track,
                       embankment=float(t["embankment_length"]), alpha_deck=float(t["deck_expansion"]))


def loaded_length(case, model=None) -> float:
    """Length [m] of the braking or traction force from the bridge start: tbi.loaded_length, or
    (0) the bridge's (``model``: the case's TrackBridge, made if not given)."""
    return float(case.config["tbi"]["loaded_length"]) or (model or model_of(case)).deck_length


def train_force(case, model) -> tuple[float, float, float]:
    """(q [N/m] on the rail, +x for braking, x_start, x_end [m]) of the load case's train force:
    EN 1991-2 6.5.3 over tbi.loaded_length from the bridge start, capped at 6000 / 1000 kN."""
    from bridgetrain.models import track_bridge as tb

    load_case = case.config["tbi"]["load_case"]
    length = loaded_length(case, model)
    if load_case.endswith("traction"):
        return -tb.en_traction_force(length) / length, 0.0, length
    return tb.en_braking_force(length) / length, 0.0, length


def _deck_ends(result) -> tuple[np.ndarray, list[str]]:
    """Relative longitudinal displacement at each deck end: the first deck's start and the last
    deck's end against the abutments (0), each joint as the difference of the two decks."""
    ends = np.asarray(result.deck_end_displacement, dtype=float)        # (spans, 2)
    values, names = [ends[0, 0]], ["start"]
    for i in range(ends.shape[0] - 1):
        values.append(ends[i + 1, 0] - ends[i, 1])
        names.append(f"joint {i + 1}")
    values.append(ends[-1, 1])
    names.append("end")
    return np.array(values), names


def fill_static_outputs(ds: dict, out, attrs: dict | None = None) -> np.ndarray:
    """Put one state ``out`` (a TBIResult) of the model into the datasets ``ds``: the rail along x,
    the fixed bearing lines' forces and the deck ends' displacements (module docstring), each
    with ``attrs``; returns the deck ends' relative displacements [m]."""
    attrs = dict(attrs or {})
    ends, names = _deck_ends(out)
    for name, values in (("track/rail/x", out.x), ("track/rail/axial_force", out.rail_force),
                         ("track/rail/stress_additional", out.rail_stress),
                         ("track/rail/displacement", out.rail_displacement),
                         ("track/rail/relative_displacement", out.relative_displacement),
                         ("bridge/supports/tbi_force", out.support_forces)):
        ds[name] = series(name, np.asarray(values, dtype=float), attrs or None)
    ds["bridge/supports/tbi_deck_end_displacement"] = series("bridge/supports/tbi_deck_end_displacement", ends,
                                                             {"names": names, **attrs})
    return ends


def run_tbi(case, result) -> None:
    """Fill ``result`` (bridgetrain.result.Result) with the track-bridge interaction load case
    ``tbi.load_case`` of ``case``: datasets and summary (module docstring)."""
    from bridgetrain.models import track_bridge as tb

    start = _time.perf_counter()
    model = model_of(case)
    load_case = case.config["tbi"]["load_case"]
    d_t = float(case.config["tbi"]["deck_temperature_change"])
    rail_dt = float(case.config["track"]["rail_temperature_change"])
    if load_case == "temperature":
        out = tb.rail_temperature(model, rail_dt, deck_dT=d_t) if rail_dt else tb.deck_temperature(model, d_t)
    else:
        q, x0, x1 = train_force(case, model)
        if load_case.startswith("temperature+"):
            out = tb.temperature_then_braking(model, d_t, q, x0, x1)
        else:
            out = tb.braking(model, q, x0, x1)
    applied = float(out.applied_force)
    ds = result.datasets
    ds["time"] = series("time", np.zeros(1))
    ends = fill_static_outputs(ds, out)
    support = float(np.sum(out.support_forces))
    result.summary = {
        "max_rail_stress_compression": out.max_compression_stress,
        "max_rail_stress_tension": out.max_tension_stress,
        "max_deck_end_displacement": float(np.max(np.abs(ends))),
        # shares of the train's force: for braking or traction alone (a combined case's bearing
        # force holds the temperature's too)
        "support_share": support / applied if applied and "+" not in load_case else np.nan,
        "rail_share": 1.0 - support / applied if applied and "+" not in load_case else np.nan,
        "tbi_equilibrium_error": float(out.equilibrium_error),
    }
    result.time_reached = 0.0
    result.solver_stats = {"steps": int(out.steps), "newton_iterations": int(out.iterations),
                           "solve_time": _time.perf_counter() - start}
