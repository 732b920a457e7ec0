"""The outputs and metrics that ``bridgetrain.studies.resonance`` writes (its declarations, importing no code).

ENVELOPED: the metrics the study envelopes over the mass bounds."""
from bridgetrain.declarations import declare

# the metrics enveloped over the mass bounds, with their units; min_* metrics take the smaller value
ENVELOPED = {"max_acceleration_en1990": "m s-2", "daf": "-", "daf_moment": "-", "max_deflection": "m",
             "max_moment": "N m", "max_shear": "N", "max_bearing_vertical": "N", "min_bearing_force": "N",
             "max_end_rotation": "rad", "max_deck_end_displacement": "m"}

declare("resonance study", "study/resonance/predicted_speeds", "m s-1", ("resonance",),
        "v_i = n0 D / i within the speed range")
declare("resonance study", "study/resonance/{variant}/found_speeds", "m s-1", ("peak",),
        "speeds of the local maxima of the EN 1990 deck acceleration (refined when the study refines)")
declare("resonance study", "study/en1991/phi2", "-", (), "EN 1991-2 Phi2 (careful maintenance)")
declare("resonance study", "study/en1991/phi3", "-", (), "EN 1991-2 Phi3 (standard maintenance)")
declare("resonance study", "study/en1991/speeds", "m s-1", ("speed",),
        "speeds of the study: the grid and every refined speed")
declare("resonance study", "study/en1991/annex_c_factor", "-", ("speed",),
        "EN 1991-2 Annex C real-train factor 1 + phi' + phi''/2")
declare("resonance study", "study/bounds/{variant}/speeds", "m s-1", ("speed",),
        "speeds of the mass-bound envelope: the union of both bounds' finished runs")
for _m, _u in ENVELOPED.items():
    declare("resonance study", f"study/bounds/{{variant}}/{_m}_envelope", _u, ("speed",),
            f"{_m}: envelope over the EN 1991-2 6.4.6.3.2 mass bounds (each bound interpolated between its runs; "
            f"{'the smaller' if _m.startswith('min_') else 'the larger'} value)")
    declare("resonance study", f"study/bounds/{{variant}}/{_m}_mass_factor", "-", ("speed",),
            f"{_m}: the mass factor (bound) that governs the envelope at each speed")
declare("resonance study", "study/comparison/speeds", "m s-1", ("speed",), "speeds run in both variants")
declare("resonance study", "study/comparison/{metric}_ratio", "-", ("speed",), "a metric: nonlinear / linear at each speed")
