"""Track-bridge interaction (``bridgetrain study tbi``): the quasi-static longitudinal load cases
of UIC 774-3 / EN 1991-2 6.5.4 on the case's bridge and track (toolbox/tbi_run.py,
models/track_bridge.py), one run per load case (option ``load_cases``; default every one:
temperature, braking, traction, temperature+braking, temperature+traction; run names
``tbi_<load case>``, "+" written "_").

Per run: the additional rail force and stress along x, the fixed bearings' forces, the deck-end
displacements and the summary (max_rail_stress_compression / _tension, max_deck_end_displacement,
support_share, rail_share). /study/tbi/ gets the EN 1991-2 6.5.3 braking and traction forces of
the loaded length and, per load case, the largest additional compressive and tensile rail stress
against the EN 1991-2 6.5.4.5.1 limits (72 / 92 MPa). The report draws the rail stress along x of
every load case and the bearing forces (``bridgetrain info`` / the sign-off page check them).
"""
from __future__ import annotations

import numpy as np

from bridgetrain.catalogue import series
from bridgetrain.declarations.studies import tbi as _declared  # noqa: F401 (this module's outputs and metrics)
from bridgetrain.errors import ConfigError, closest
from bridgetrain.runner import RunSpec
from bridgetrain.studies.registry import Study, StudyOption, register_study
from bridgetrain.tbi_run import CROSSING_CASES, LOAD_CASES


def run_name(load_case: str) -> str:
    """The run name of a TBI load case (``tbi_temperature_crossing``)."""
    return "tbi_" + load_case.replace("+", "_")


def plan(case, options: dict):
    """(parameters, [RunSpec]): one run per track-bridge load case asked for (all by default)."""
    cases = options.get("load_cases") or list(LOAD_CASES)
    for c in cases:
        if c not in LOAD_CASES + CROSSING_CASES:
            raise ConfigError("--load-cases", c, "load cases from: " + ", ".join(LOAD_CASES + CROSSING_CASES),
                              closest(c, LOAD_CASES + CROSSING_CASES))
    specs = [RunSpec(run_name(c), c, {"tbi.load_case": c}) for c in cases]
    return {"load_cases": list(cases)}, specs


def post(case, parameters: dict, summary: dict) -> dict:
    """EN forces of the loaded length; the rail stresses per load case against the EN limits."""
    from bridgetrain.models import track_bridge as tb
    from bridgetrain.tbi_run import loaded_length

    length = loaded_length(case)
    comp = np.asarray(summary["max_rail_stress_compression"], dtype=float)
    tens = np.asarray(summary["max_rail_stress_tension"], dtype=float)
    return {"tbi/braking_force": series("study/tbi/braking_force", np.array(tb.en_braking_force(length))),
            "tbi/traction_force": series("study/tbi/traction_force", np.array(tb.en_traction_force(length))),
            "tbi/compression_utilisation": series("study/tbi/compression_utilisation",
                                                  comp / tb.RAIL_STRESS_LIMIT_COMPRESSION),
            "tbi/tension_utilisation": series("study/tbi/tension_utilisation", tens / tb.RAIL_STRESS_LIMIT_TENSION)}


STUDY = register_study(Study(
    "tbi", "track-bridge interaction: rail stresses, bearing forces and deck-end displacements (UIC 774-3)",
    plan, post,
    options=(StudyOption("load_cases", "names", "comma-separated load cases (default the first five): "
                         + ", ".join(LOAD_CASES + CROSSING_CASES)),),
    governing_metric="max_rail_stress_compression", figures=("tbi_rail_stress", "tbi_support_forces")))
