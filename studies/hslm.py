"""EN 1991-2 dynamic analysis as one study (``bridgetrain study hslm``): every HSLM train over the
speed range, the envelope, the governing train and speed, the EN 1990 A2 deck check.

Trains: the options' ``trains`` (default A1..A10, EN 1991-2 Annex E, Table E.1), each as moving
forces (``train.kind = "hslm"``) on the case's span. Speeds: the options' ``speeds`` [m/s], or
by default EN 1991-2 6.4.6.2 (2): from 40 m/s (144 km/h) to 1.2 x the line speed (``line_speed``,
default 350 km/h: 420 km/h) every 5 km/h, both ends included (144, 149, ..., 419, 420 km/h).
Then, per train, each local peak of the EN deck acceleration and of the DAF on that grid is
refined (option ``refine``, default on with the default grid, off with ``speeds``; toolbox/sweep.py
``refine_speeds``: down to a 0.5 km/h bracket or a peak moving < 0.5 %, at most 8 runs a peak and
max(16, grid runs) in all), so the trains' speeds differ.

/study/hslm/ gets per train and speed the EN 1990 deck acceleration, the deflection and the DAF
of deflection, moment and shear (matrices (train, speed) over the union of every train's speeds,
NaN where a train has no run), their envelopes over the trains per speed with the governing
train (a train without a run at a speed counts there with its value interpolated linearly
between its runs on either side: the envelope does not dip where another train was refined),
and the governing train and speed of the whole study (its runs: a refined peak) for the
acceleration and the deflection; /study/en1991/ the dynamic factors at the speeds. The report
draws the envelope with the EN 1990 A2.4.4.2.1 limit (3.5 m/s2 ballasted, 5 m/s2 direct
fastening, chosen with ``report --deck``) and writes the check.
"""
from __future__ import annotations

import numpy as np

from bridgetrain.catalogue import series
from bridgetrain.declarations.studies.hslm import METRICS
from bridgetrain.errors import ConfigError, closest
from bridgetrain.models.hslm import TRAINS
from bridgetrain.runner import RunSpec
from bridgetrain.studies.registry import REFINE_OPTION, Study, StudyOption, refine_choice, register_study
from bridgetrain.sweep import speed_grid, speed_tag, union_speeds

MIN_SPEED = 40.0            # m/s, EN 1991-2 6.4.6.2 (2): speeds from 40 m/s
DEFAULT_LINE_SPEED = 350 / 3.6
STEP = 5 / 3.6


def plan(case, options: dict):
    """(parameters, [RunSpec]): a run per HSLM train and speed [m s-1] (default grid: 144 km/h to 1.2 x
    the line speed, EN 1991-2 6.4.6.2)."""
    trains = [t.upper() for t in (options.get("trains") or TRAINS)]
    for t in trains:
        if t not in TRAINS:
            raise ConfigError("--trains", t, "HSLM trains A1..A10, comma-separated", closest(t, TRAINS))
    line = options.get("line_speed", DEFAULT_LINE_SPEED)
    from bridgetrain.config import SCHEMA
    highest = SCHEMA["motion"]["speed"].high / 1.2      # m/s: 1.2 x the line speed within motion.speed's range
    if not 0 < line <= highest:
        raise ConfigError("--line-speed", round(line * 3.6, 3), f"a line speed in km/h, > 0 and <= {highest * 3.6:g} "
                          f"(the range ends at 1.2 x it, motion.speed <= {highest * 1.2 * 3.6:g} km/h)")
    if options.get("speeds") is not None:
        speeds = np.asarray(options["speeds"], dtype=float)
    else:
        top = 1.2 * line
        if top < MIN_SPEED:
            raise ConfigError("--line-speed", round(line * 3.6, 3),
                              f"at least {MIN_SPEED * 3.6 / 1.2:.0f} km/h (the range starts at 144 km/h, EN 1991-2 6.4.6.2)")
        speeds = speed_grid(MIN_SPEED, top, STEP, decimals=2)
    refine = refine_choice(options, options.get("speeds") is None)
    specs = []
    for t in trains:
        specs += [run_spec(t, v) for v in speeds]
    return {"trains": trains, "speeds": [float(v) for v in speeds], "line_speed": float(line), "refine": refine}, specs


def run_spec(train: str, speed: float) -> RunSpec:
    """The run of HSLM train ``train`` at ``speed`` [m s-1], e.g. ``A1_v420.0kmh``."""
    from bridgetrain.models.hslm import hslm_train
    # the axles explicitly: a study's runs start from the resolved configuration, whose
    # axle_positions would otherwise stay those of the case's own train
    x, p = hslm_train(train)
    axles = {"train.kind": "hslm", "train.name": train, "train.axle_positions": [float(a) for a in x],
             "train.axle_loads": [float(a) for a in p]}
    return RunSpec(f"{train}_v{speed_tag(speed)}kmh", train, {**axles, "motion.speed": float(speed)})


def refine(case, parameters: dict, summary: dict) -> list:
    """The next round of peak refinement per train (toolbox/sweep.py ``refine_speeds``)."""
    from bridgetrain.sweep import refine_speeds
    return [run_spec(t, v) for t, v in refine_speeds(parameters["speeds"], summary)]


def _filled(table: np.ndarray, speeds: np.ndarray) -> np.ndarray:
    """Each row's NaN between two of its values filled by linear interpolation in speed."""
    out = table.copy()
    for row in out:
        ok = np.isfinite(row)
        if ok.sum() >= 2:
            inside = ~ok & (speeds > speeds[ok][0]) & (speeds < speeds[ok][-1])
            row[inside] = np.interp(speeds[inside], speeds[ok], row[ok])
    return out


def post(case, parameters: dict, summary: dict) -> dict:
    """Per train and speed the metrics, their envelope over the trains, the governing ones."""
    from bridgetrain.studies.resonance import en1991_factors
    trains = parameters["trains"]
    speeds = union_speeds(parameters["speeds"], summary)
    labels, status = np.asarray(summary["label"]), np.asarray(summary["status"])
    v = np.asarray(summary["speed"], dtype=float)
    out = {**en1991_factors(case, speeds), "hslm/speeds": series("study/hslm/speeds", speeds),
           "hslm/trains": series("study/hslm/trains", np.arange(len(trains)), {"names": trains})}
    for metric in METRICS:
        if metric not in summary:
            continue
        values = np.asarray(summary[metric], dtype=float)
        table = np.full((len(trains), speeds.size), np.nan)
        run = np.full(table.shape, -1)
        for i, t in enumerate(trains):
            for k in np.flatnonzero((labels == t) & (status == "ok")):
                j = int(np.argmin(np.abs(speeds - v[k])))
                if abs(speeds[j] - v[k]) <= 1e-6 and run[i, j] < 0:
                    table[i, j], run[i, j] = values[k], k
        out[f"hslm/{metric}"] = series(f"study/hslm/{metric}", table, {"trains": trains})
        finite = np.isfinite(table)
        filled = _filled(table, speeds)
        some = np.isfinite(filled)
        envelope = np.where(some.any(axis=0), np.nanmax(np.where(some, filled, -np.inf), axis=0), np.nan)
        governing = np.where(some.any(axis=0), np.argmax(np.where(some, filled, -np.inf), axis=0), -1)
        out[f"hslm/envelope/{metric}"] = series(f"study/hslm/envelope/{metric}", envelope)
        out[f"hslm/envelope/{metric}_train"] = series(f"study/hslm/envelope/{metric}_train", governing,
                                                      {"trains": trains})
        if finite.any():
            i, j = np.unravel_index(np.argmax(np.where(finite, table, -np.inf)), table.shape)
            out[f"hslm/governing/{metric}"] = series(f"study/hslm/governing/{metric}", np.array(table[i, j]),
                                                     {"train": trains[i], "speed": float(v[run[i, j]]),
                                                      "run": str(summary["run"][run[i, j]])})
    return out


STUDY = register_study(Study(
    "hslm", "EN 1991-2 HSLM A1..A10 over the speed range: envelope, governing train and speed", plan, post,
    refine=refine,
    options=(StudyOption("trains", "names", "HSLM trains, comma-separated (default A1..A10)"),
             StudyOption("speeds", "speeds", "speeds in km/h START:STOP:STEP (default 144 km/h to 1.2 x the line "
                         "speed every 5 km/h, both ends included)", "km/h"),
             StudyOption("line_speed", "kmh", "line speed in km/h (default 350): the range ends at 1.2 x it", "km/h"),
             REFINE_OPTION),
    figures=("hslm_envelope_vs_speed", "hslm_daf_envelope_vs_speed"),
    base=(("train.kind", "hslm"), ("train.name", "A1")),
    histories="governing"))     # 570 crossings and their refinement: the governing ones keep their chosen time histories (history_selection; --histories all: every one)
