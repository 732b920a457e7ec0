"""Accelerating train (``bridgetrain study accelerating``): force-driven freight train pulled by a
tractive force at its head (F = min(force, power / v), [traction]), from the case's speed with
the first axle at ``start_position`` (default 20 m before the span), once per tractive force of
the options' ``forces`` [N] (default: the case's traction.force or 300 kN) and per variant.

The locomotive is not modelled (its pull acts on the first wagon; its axles and their traction
reaction on the span are not in the model), so the bearings see the wagons' inertia and
suspension only; /study/ gets the EN 1991-2 traction force for comparison.
"""
from __future__ import annotations

import numpy as np

from bridgetrain import en1991
from bridgetrain.catalogue import series
from bridgetrain.declarations.studies import accelerating as _declared  # noqa: F401 (this module's outputs and metrics)
from bridgetrain.studies import braking
from bridgetrain.studies.registry import Study, StudyOption, register_study
from bridgetrain.studies.resonance import VARIANTS_OPTION


def plan(case, options: dict):
    """The braking study's plan with traction: (parameters, [RunSpec]) (studies/braking.py)."""
    return braking.plan(case, options, traction=True)


def post(case, parameters: dict, summary: dict) -> dict:
    """The EN 1991-2 traction force [N] of the case's loaded length, under /study/."""
    return {"en1991/traction_force": series("study/en1991/traction_force",
                                            np.array(en1991.traction_force(case.span.loaded_length())))}


STUDY = register_study(Study(
    "accelerating", "the train pulled by each tractive force", plan, post,
    options=(StudyOption("forces", "floats", "tractive forces, comma-separated", "N"), VARIANTS_OPTION,
             StudyOption("start_position", "float", "x of the first axle at the start (default -20 m)", "m")),
    governing_metric="max_bearing_longitudinal", figures=("bearing_longitudinal_by_run",),
    reference_force=("en1991/traction_force", "EN 1991-2 traction force 33 kN/m·L")))
