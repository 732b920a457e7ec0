"""EN 1991-2 dynamic analysis as one study (``bridgetrain study hslm``): every HSLM train over the
speed range, the envelope, the governing train and speed, the EN 1990 A2 deck check.

Trains: the options' ``trains`` (default A1..A10, EN 1991-2 Annex E, Table E.1), each as moving
forces (``train.kind = "hslm"``) on the case's span. Speeds: the options' ``speeds`` [m/s], or
by default EN 1991-2 6.4.6.2 (2): from 40 m/s (144 km/h) to 1.2 x the line speed (``line_speed``,
default 350 km/h: 420 km/h) every 5 km/h.

/study/hslm/ gets per train and speed the EN 1990 deck acceleration, the deflection and the DAF
of deflection, moment and shear (matrices (train, speed)), their envelopes over the trains per
speed with the governing train, and the governing train and speed of the whole study for the
acceleration and the deflection; /study/en1991/ the dynamic factors at the speeds. The report
draws the envelope with the EN 1990 A2.4.4.2.1 limit (3.5 m/s2 ballasted, 5 m/s2 direct
fastening, chosen with ``report --deck``) and writes the check.
"""
from __future__ import annotations

import numpy as np

from bridgetrain.catalogue import declare, series
from bridgetrain.errors import ConfigError, closest
from bridgetrain.runner import RunSpec
from bridgetrain.studies import Study, StudyOption, register_study

TRAINS = tuple(f"A{k}" for k in range(1, 11))
METRICS = {"max_acceleration_en1990": "m s-2", "max_deflection": "m", "daf": "-", "daf_moment": "-", "daf_shear": "-"}
MIN_SPEED = 40.0            # m/s, EN 1991-2 6.4.6.2 (2): speeds from 40 m/s
DEFAULT_LINE_SPEED = 350 / 3.6
STEP = 5 / 3.6


def plan(case, options: dict):
    trains = [t.upper() for t in (options.get("trains") or TRAINS)]
    for t in trains:
        if t not in TRAINS:
            raise ConfigError("--trains", t, "HSLM trains A1..A10, comma-separated", closest(t, TRAINS))
    line = options.get("line_speed", DEFAULT_LINE_SPEED)
    if not 0 < line <= 600 / 3.6:
        raise ConfigError("--line-speed", round(line * 3.6, 3), "a line speed in km/h, > 0 and <= 600")
    if options.get("speeds") is not None:
        speeds = np.asarray(options["speeds"], dtype=float)
    else:
        top = 1.2 * line
        if top < MIN_SPEED:
            raise ConfigError("--line-speed", round(line * 3.6, 3),
                              f"at least {MIN_SPEED * 3.6 / 1.2:.0f} km/h (the range starts at 144 km/h, EN 1991-2 6.4.6.2)")
        speeds = np.arange(MIN_SPEED * 3.6, top * 3.6 + 1e-9, STEP * 3.6) / 3.6
    from bridgetrain.models.hslm import hslm_train
    specs = []
    for t in trains:
        # the axles explicitly: a study's runs start from the resolved configuration, whose
        # axle_positions would otherwise stay those of the case's own train
        x, p = hslm_train(t)
        axles = {"train.kind": "hslm", "train.name": t, "train.axle_positions": [float(a) for a in x],
                 "train.axle_loads": [float(a) for a in p]}
        specs += [RunSpec(f"{t}_v{v * 3.6:05.1f}kmh", t, {**axles, "motion.speed": float(v)}) for v in speeds]
    return {"trains": trains, "speeds": [float(v) for v in speeds], "line_speed": float(line)}, specs


def post(case, parameters: dict, summary: dict) -> dict:
    """Per train and speed the metrics, their envelope over the trains, the governing ones."""
    from bridgetrain.studies.resonance import en1991_factors
    trains, speeds = parameters["trains"], np.asarray(parameters["speeds"])
    labels, status = np.asarray(summary["label"]), np.asarray(summary["status"])
    v = np.asarray(summary["speed"], dtype=float)
    out = {**en1991_factors(case, speeds), "hslm/speeds": series("study/hslm/speeds", speeds),
           "hslm/trains": series("study/hslm/trains", np.arange(len(trains)), {"names": trains})}
    for metric in METRICS:
        if metric not in summary:
            continue
        values = np.asarray(summary[metric], dtype=float)
        table = np.full((len(trains), speeds.size), np.nan)
        for i, t in enumerate(trains):
            for j, s in enumerate(speeds):
                sel = (labels == t) & (status == "ok") & np.isclose(v, s, rtol=0, atol=1e-6)
                if sel.any():
                    table[i, j] = values[sel][0]
        out[f"hslm/{metric}"] = series(f"study/hslm/{metric}", table, {"trains": trains})
        finite = np.isfinite(table)
        envelope = np.where(finite.any(axis=0), np.nanmax(np.where(finite, table, -np.inf), axis=0), np.nan)
        governing = np.where(finite.any(axis=0), np.argmax(np.where(finite, table, -np.inf), axis=0), -1)
        out[f"hslm/envelope/{metric}"] = series(f"study/hslm/envelope/{metric}", envelope)
        out[f"hslm/envelope/{metric}_train"] = series(f"study/hslm/envelope/{metric}_train", governing,
                                                      {"trains": trains})
        if finite.any():
            i, j = np.unravel_index(np.argmax(np.where(finite, table, -np.inf)), table.shape)
            out[f"hslm/governing/{metric}"] = series(f"study/hslm/governing/{metric}", np.array(table[i, j]),
                                                     {"train": trains[i], "speed": float(speeds[j])})
    return out


declare("hslm study", "study/hslm/speeds", "m s-1", ("speed",), "speeds of the study")
declare("hslm study", "study/hslm/trains", "-", ("train",), "index of each HSLM train; attr names")
for _m, _u in METRICS.items():
    declare("hslm study", f"study/hslm/{_m}", _u, ("train", "speed"), f"{_m} of every train at every speed; attr trains")
    declare("hslm study", f"study/hslm/envelope/{_m}", _u, ("speed",), f"{_m}: largest over the trains at each speed")
    declare("hslm study", f"study/hslm/envelope/{_m}_train", "-", ("speed",),
            f"index (attr trains) of the train giving the envelope of {_m} at each speed, -1 none")
    declare("hslm study", f"study/hslm/governing/{_m}", _u, (),
            f"{_m}: largest of the study; attrs train, speed [m/s]")

STUDY = register_study(Study(
    "hslm", "EN 1991-2 HSLM A1..A10 over the speed range: envelope, governing train and speed", plan, post,
    options=(StudyOption("trains", "names", "HSLM trains, comma-separated (default A1..A10)"),
             StudyOption("speeds", "speeds", "speeds in km/h START:STOP:STEP (default 144 km/h to 1.2 x the line "
                         "speed every 5 km/h)", "km/h"),
             StudyOption("line_speed", "kmh", "line speed in km/h (default 350): the range ends at 1.2 x it", "km/h")),
    figures=("hslm_envelope_vs_speed", "hslm_daf_envelope_vs_speed"),
    base=(("train.kind", "hslm"), ("train.name", "A1")),
    histories="governing"))     # 290 crossings: the governing ones keep their time histories (--histories all: every one)
