"""Resonance-zone speed sweep, linear vs nonlinear (``bridgetrain study resonance``).

Speeds: the options' ``speeds`` [m/s], or by default a 5 km/h grid over the train's speed range
(``v_min``..``v_max``, default 40..120 km/h for freight; both ends included, in km/h to 0.01)
plus the resonance speeds v_i = n0 D / i inside it (n0: the span's first vertical frequency,
Euler-Bernoulli; D: the wagon length over couplers; in km/h to 0.01). Every speed runs once per
variant: "linear" (every nonlinear element off) and "nonlinear" (friction, clearances and the
S1002 profile law on), unless the options name ``variants``. Then, per variant, each local peak
of the EN deck acceleration and of the DAF on that grid is refined (option ``refine``, default
on with the default grid, off with ``speeds``; toolbox/sweep.py ``refine_speeds``: down to a
0.5 km/h bracket or a peak moving < 0.5 %, at most 8 runs a peak and max(16, grid runs) in all),
so the variants' speeds differ. Per run the summary has every metric (deck peak deflection, DAF
against the same train's static deflection, EN 1990 filtered deck acceleration, wheel unloading,
Y/Q, coupler and bearing forces); /study/ gets the predicted resonance speeds, the speeds of the
peaks found per variant (refined), the EN 1991-2 Phi2, Phi3 and Annex C factors at every speed
(the union of the variants' speeds), and with both variants the nonlinear/linear ratio of every
metric at each speed run in both (comparison/<metric>_ratio).
"""
from __future__ import annotations

import numpy as np

from bridgetrain import en1991
from bridgetrain.catalogue import series
from bridgetrain.declarations.studies.resonance import ENVELOPED
from bridgetrain.runner import RunSpec
from bridgetrain.studies.registry import REFINE_OPTION, Study, StudyOption, refine_choice, register_study
from bridgetrain.sweep import speed_grid, speed_tag, union_speeds

STEP = 5 / 3.6       # m/s, the default grid's step
VARIANTS = {
    "linear": {"nonlinear.friction": False, "nonlinear.clearances": False, "nonlinear.wheel_profile": "cone-1:20"},
    "nonlinear": {"nonlinear.friction": True, "nonlinear.clearances": True, "nonlinear.wheel_profile": "S1002"},
}


def variants_of(options: dict, default: list[str]) -> list[str]:
    """The options' ``variants`` (checked against VARIANTS: ConfigError naming the bad one), or
    ``default``."""
    from bridgetrain.errors import ConfigError, closest
    variants = options.get("variants") or default
    for v in variants:
        if v not in VARIANTS:
            raise ConfigError("--variants", v, "names from: " + ", ".join(VARIANTS), closest(v, VARIANTS))
    return list(variants)


def wagon_spacing(case) -> float:
    """Regular axle-group spacing D [m]: the wagon length over couplers (freight), else the
    distance between the first axles of consecutive vehicles if regular, else the train length."""
    from bridgetrain.models.presets import wagon_preset
    tr = case.config["train"]
    if tr["kind"] in ("freight", "moving-forces") and tr["wagon"]:
        return float(wagon_preset(tr["wagon"])["axles"]["length_over_couplers"])
    return float(case.axle_positions[-1]) or 1.0


BOUNDS = ("lower", "upper")


def mass_bounds(case, options: dict):
    """The mass bounds [lower, upper] (EN 1991-2 6.4.6.3.2) of the study: ``--bounds`` or
    bridge.mass_bounds, None without."""
    from bridgetrain.config import check_mass_bounds
    bounds = options.get("bounds")
    if bounds is not None:
        check_mass_bounds(bounds, "--bounds")
        return [float(b) for b in bounds]
    bounds = case.config["bridge"].get("mass_bounds")
    return [float(b) for b in bounds] if bounds else None


def labels_of(variants: list[str], bounds) -> list[str]:
    """Run labels: the variants, or with mass bounds each variant at both, e.g. linear_lower."""
    return list(variants) if not bounds else [f"{v}_{b}" for v in variants for b in BOUNDS]


def label_changes(label: str, bounds) -> dict:
    """The configuration changes of a run label: its variant's, and its bound's mass factor."""
    variant, _, bound = label.rpartition("_") if label.rsplit("_", 1)[-1] in BOUNDS else (label, "", "")
    changes = dict(VARIANTS[variant])
    if bound:
        changes["bridge.mass_factor"] = float(bounds[BOUNDS.index(bound)])
    return changes


def plan(case, options: dict):
    """Runs of every variant (at both mass bounds, if any) at the grid speeds plus the predicted
    resonance speeds n0 D / i (of every bound's n0: the upper-bound mass gives the lowest)."""
    n0 = case.span.vertical_frequency(1)
    d = wagon_spacing(case)
    v_min, v_max = options.get("v_min", 40 / 3.6), options.get("v_max", 120 / 3.6)
    bounds = mass_bounds(case, options)
    predicted = en1991.resonance_speeds(n0, d, v_min, v_max)
    if bounds:     # f ~ 1/sqrt(mass): the bounds' own frequencies
        predicted = sorted({(i, v) for b in bounds for i, v in en1991.resonance_speeds(
            case.with_changes({"bridge.mass_factor": b}).span.vertical_frequency(1), d, v_min, v_max)},
            key=lambda iv: iv[1])
    if options.get("speeds") is not None:
        speeds = np.asarray(options["speeds"], dtype=float)
    else:
        if not 0 < v_min <= v_max:
            from bridgetrain.errors import ConfigError
            raise ConfigError("--v-max", v_max, f"a speed >= v_min ({v_min:g} m/s = {v_min * 3.6:g} km/h) > 0")
        grid = np.round(speed_grid(v_min, v_max, STEP, decimals=2) * 3.6, 2)
        kmh = np.unique(np.concatenate([grid, np.round([v * 3.6 for _, v in predicted], 2)]))
        speeds = kmh[np.concatenate([[True], np.diff(kmh) > 0.005])] / 3.6
    variants = variants_of(options, list(VARIANTS))
    labels = labels_of(variants, bounds)
    specs = [run_spec(label, v, bounds) for label in labels for v in speeds]
    parameters = {"speeds": [float(v) for v in speeds], "variants": variants, "labels": labels, "bounds": bounds,
                  "n0": n0, "wagon_spacing": d, "predicted_resonance_speeds": [v for _, v in predicted],
                  "refine": refine_choice(options, options.get("speeds") is None)}
    return parameters, specs


def run_spec(label: str, speed: float, bounds=None) -> RunSpec:
    """The run of ``label`` (a variant, or variant_bound) at ``speed`` [m s-1], e.g.
    ``linear_v080.0kmh``, ``linear_upper_v080.0kmh``."""
    return RunSpec(f"{label}_v{speed_tag(speed)}kmh", label, {**label_changes(label, bounds), "motion.speed": float(speed)})


def refine(case, parameters: dict, summary: dict) -> list:
    """The next round of peak refinement per run label (toolbox/sweep.py ``refine_speeds``)."""
    from bridgetrain.sweep import refine_speeds
    bounds = parameters.get("bounds")
    return [run_spec(label, v, bounds) for label, v in refine_speeds(parameters["speeds"], summary)]


def en1991_factors(case, speeds) -> dict:
    """The EN 1991-2 dynamic factors of the span at the study's speeds [m/s]: Phi2, Phi3 (6.4.5.2,
    L_phi of Table 6.2) and the Annex C factor 1 + phi' + phi''/2 at each speed (n0 of the span)."""
    length, n0 = case.span.determinant_length(), case.span.vertical_frequency(1)
    speeds = np.asarray(speeds, dtype=float)
    return {"en1991/phi2": series("study/en1991/phi2", np.array(en1991.phi2(length))),
            "en1991/phi3": series("study/en1991/phi3", np.array(en1991.phi3(length))),
            "en1991/speeds": series("study/en1991/speeds", speeds),
            "en1991/annex_c_factor": series("study/en1991/annex_c_factor", en1991.annex_c_factor(speeds, length, n0))}


def post(case, parameters: dict, summary: dict) -> dict:
    """Study-level results: resonance speeds predicted and found, EN 1991-2 values."""
    out = {
        "resonance/predicted_speeds": series("study/resonance/predicted_speeds",
                                             np.asarray(parameters["predicted_resonance_speeds"])),
        **en1991_factors(case, union_speeds(parameters["speeds"], summary)),
    }
    labels = np.asarray(summary["label"])
    for variant in parameters.get("labels") or parameters["variants"]:
        sel = (labels == variant) & (np.asarray(summary["status"]) == "ok")
        v, acc = summary["speed"][sel], summary["max_acceleration_en1990"][sel]
        order = np.argsort(v)
        v, acc = v[order], acc[order]
        peaks = found_peaks(v, acc)
        out[f"resonance/{variant}/found_speeds"] = series(f"study/resonance/{variant}/found_speeds",
                                                          np.asarray(peaks, dtype=float))
    if {"linear", "nonlinear"} <= set(parameters["variants"]):
        out.update(_nonlinear_vs_linear(summary))
    if parameters.get("bounds"):
        out.update(bounds_envelope(parameters["variants"], parameters["bounds"], summary))
    return out


def bounds_envelope(variants: list[str], bounds, summary: dict) -> dict:
    """EN 1991-2 6.4.6.3.2: per variant, the envelope over the two mass bounds of every ENVELOPED
    metric vs speed. Speeds: the union of both bounds' finished runs [m s-1]; each bound's curve is
    interpolated linearly between its own runs (NaN outside them), the envelope is the larger
    value (the smaller for min_* metrics) and ``*_mass_factor`` the mass factor that gives it."""
    labels, status = np.asarray(summary["label"]), np.asarray(summary["status"])
    speed = np.asarray(summary["speed"], dtype=float)
    out = {}
    for variant in variants:
        runs = [(labels == f"{variant}_{b}") & (status == "ok") for b in BOUNDS]
        v = np.unique(np.concatenate([speed[sel] for sel in runs]))
        out[f"bounds/{variant}/speeds"] = series(f"study/bounds/{variant}/speeds", v)
        for metric in ENVELOPED:
            if metric not in summary:
                continue
            curves = []
            for sel in runs:
                order = np.argsort(speed[sel])
                x, y = speed[sel][order], np.asarray(summary[metric], dtype=float)[sel][order]
                if x.size == 0:
                    curves.append(np.full(v.size, np.nan))
                    continue
                c = np.interp(v, x, y)
                c[(v < x[0]) | (v > x[-1])] = np.nan
                curves.append(c)
            curves = np.array(curves)
            lowest = metric.startswith("min_")
            filled = np.where(np.isnan(curves), np.inf if lowest else -np.inf, curves)
            pick = filled.argmin(axis=0) if lowest else filled.argmax(axis=0)
            envelope = curves[pick, np.arange(v.size)]
            factor = np.where(np.isnan(envelope), np.nan, np.asarray(bounds, dtype=float)[pick])
            out[f"bounds/{variant}/{metric}_envelope"] = series(f"study/bounds/{variant}/{metric}_envelope", envelope)
            out[f"bounds/{variant}/{metric}_mass_factor"] = series(f"study/bounds/{variant}/{metric}_mass_factor",
                                                                 factor)
    return out


def found_peaks(v: np.ndarray, values: np.ndarray) -> list[float]:
    """Speeds [m s-1] of the local maxima of ``values`` over the sorted speeds ``v`` (inner points
    not below their neighbours), one per peak: two maxima with no dip of more than 5 % (LOCAL_RTOL
    of the smaller) between them are one peak, at the larger (the runs of one refined peak around
    a flat or noisy top)."""
    from bridgetrain.sweep import LOCAL_RTOL
    inner = [k for k in range(1, v.size - 1) if values[k] >= values[k - 1] and values[k] >= values[k + 1]]
    peaks: list[int] = []
    for k in inner:
        if peaks:
            j = peaks[-1]
            if values[j:k + 1].min() >= (1 - LOCAL_RTOL) * min(values[j], values[k]):
                if values[k] > values[j]:
                    peaks[-1] = k
                continue
        peaks.append(k)
    return [float(v[k]) for k in peaks]


COMPARED = ("max_deflection", "max_acceleration_en1990", "max_wheel_unloading", "max_Y_over_Q", "daf",
            "max_coupler_force", "max_bearing_longitudinal")


def _nonlinear_vs_linear(summary: dict) -> dict:
    """Per speed run in both variants: nonlinear / linear of every compared metric [-]."""
    labels, status = np.asarray(summary["label"]), np.asarray(summary["status"])
    speed = np.asarray(summary["speed"])
    ok = status == "ok"
    lin = {round(float(v), 6): k for k, v in enumerate(speed) if ok[k] and labels[k] == "linear"}
    non = {round(float(v), 6): k for k, v in enumerate(speed) if ok[k] and labels[k] == "nonlinear"}
    common = sorted(set(lin) & set(non))
    out = {"comparison/speeds": series("study/comparison/speeds", np.asarray(common))}
    for key in COMPARED:
        a = np.array([summary[key][lin[v]] for v in common])
        b = np.array([summary[key][non[v]] for v in common])
        with np.errstate(divide="ignore", invalid="ignore"):
            ratio = np.where(a != 0, b / a, np.nan)
        out[f"comparison/{key}_ratio"] = series(f"study/comparison/{key}_ratio", ratio,
                                                description=f"{key}: nonlinear / linear at each speed")
    return out


VARIANTS_OPTION = StudyOption("variants", "names", "comma-separated variants: linear,nonlinear")
STUDY = register_study(Study(
    "resonance", "speed sweep over the resonance zone, linear vs nonlinear", plan, post,
    options=(StudyOption("speeds", "speeds", "speeds in km/h START:STOP:STEP (default 40..120 km/h every 5 "
                         "plus the resonance speeds n0 D / i)", "km/h"), VARIANTS_OPTION,
             StudyOption("v_min", "speed", "lower end of the default speed range: a number in m/s or with its "
                         "unit, e.g. '40 km/h' (default 40 km/h)", "m s-1"),
             StudyOption("v_max", "speed", "upper end of the default speed range, included: a number in m/s or "
                         "with its unit, e.g. '120 km/h' (default 120 km/h)", "m s-1"),
             StudyOption("bounds", "floats", "EN 1991-2 6.4.6.3.2 mass bounds LOWER,UPPER (factors on the girder's "
                         "mass, e.g. 0.9,1.3): every variant at both, labels variant_lower / variant_upper "
                         "(default bridge.mass_bounds)", "-"),
             REFINE_OPTION),
    refine=refine))
