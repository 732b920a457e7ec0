"""Braking on the span (``bridgetrain study braking``): force-driven freight train, brakes applied
with the first axle at each of the options' ``positions`` [m] (default: one train length before
the span, at the span entry, at midspan), at the case's speed, once per variant (default both:
"linear", and "nonlinear" with friction (wedges, sliding bearings), clearances (coupler slack
and draft gear) and the S1002 law; ``variants`` option).

Per run: train speed and deceleration, brake forces per axle, coupler forces along the train,
bearing forces (the longitudinal ones against the EN 1991-2 braking force 20 kN/m x L), deck
response. /study/ gets the EN braking force for the span and the peak longitudinal bearing
force per run as a fraction of it.
"""
from __future__ import annotations

import numpy as np

from bridgetrain import en1991
from bridgetrain.catalogue import series
from bridgetrain.declarations.studies import braking as _declared  # noqa: F401 (this module's outputs and metrics)
from bridgetrain.runner import RunSpec
from bridgetrain.studies.registry import Study, StudyOption, register_study
from bridgetrain.studies.resonance import VARIANTS, VARIANTS_OPTION, variants_of

FORCE_DRIVEN = {"motion.driving": "forces", "motion.acceleration": 0.0}


def plan(case, options: dict, traction: bool = False):
    """(parameters, [RunSpec]): per variant, a run per brake application position [m] (``traction``:
    per tractive force [N])."""
    length, train_length = case.span.length, float(case.axle_positions[-1])
    variants = variants_of(options, list(VARIANTS))
    if traction:
        forces = options.get("forces") or [case.config["traction"]["force"] or 300e3]
        start = options.get("start_position", -20.0)
        specs = [RunSpec(f"{variant}_F{f / 1e3:06.1f}kN", variant,
                         {**VARIANTS[variant], **FORCE_DRIVEN, "train.kind": "freight", "traction.force": float(f),
                          "motion.start_position": float(start)})
                 for variant in variants for f in forces]
        return {"forces": [float(f) for f in forces], "variants": variants, "start_position": start}, specs
    positions = options.get("positions") or [-train_length, 0.0, 0.5 * length]
    specs = []
    for variant in variants:
        for x in positions:
            start = min(float(x) - 5.0, case.config["motion"]["start_position"])
            specs.append(RunSpec(f"{variant}_brake_at_{x:+07.1f}m", variant,
                                 {**VARIANTS[variant], **FORCE_DRIVEN, "train.kind": "freight", "braking.enabled": True,
                                  "braking.start_position": float(x), "motion.start_position": start}))
    return {"positions": [float(x) for x in positions], "variants": variants}, specs


def post(case, parameters: dict, summary: dict) -> dict:
    """The EN 1991-2 braking force [N] of the loaded length and every run's largest longitudinal bearing
    force over it [-], under /study/."""
    en = en1991.braking_force(case.span.loaded_length())
    return {"en1991/braking_force": series("study/en1991/braking_force", np.array(en)),
            "bearing_longitudinal_ratio": series("study/bearing_longitudinal_ratio",
                                                 np.asarray(summary["max_bearing_longitudinal"]) / en)}


STUDY = register_study(Study(
    "braking", "brakes applied with the first axle at each position", plan, post,
    options=(StudyOption("positions", "floats", "brake application positions of the first axle, comma-separated",
                         "m"), VARIANTS_OPTION),
    governing_metric="max_bearing_longitudinal", figures=("bearing_longitudinal_by_run",),
    reference_force=("en1991/braking_force", "EN 1991-2 braking force 20 kN/m·L")))
