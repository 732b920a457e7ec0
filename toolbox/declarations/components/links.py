"""The outputs and metrics that ``bridgetrain.components.links`` writes (its declarations, importing no code)."""
from bridgetrain.declarations import TEXT, declare, metric

declare("SpanLinks", "bridge/links/x", "m", ("link",), "x of each link (cut) along the span")
declare("SpanLinks", "bridge/links/segments", "-", ("link", "side"),
        "indices of the two segments each link joins (before, after the cut)")
declare("SpanLinks", "bridge/links/force", "N", ("time", "link", "force_component"),
        "[N, V_y, V_z] at each cut, girder axes: axial (tension +), lateral and vertical shear on the "
        "positive face (dM_y/dx = -V_z), damping included, train-induced (dead load subtracted)")
declare("SpanLinks", "bridge/links/moment", "N m", ("time", "link", "moment_component"),
        "[T, M_y, M_z] at each cut: torsion, vertical bending (sagging positive), lateral bending, "
        "train-induced (dead load subtracted)")
declare("SpanLinks", "bridge/links/dead_load_force", "N", ("link", "force_component"),
        "[N, V_y, V_z] at each cut under dead load")
declare("SpanLinks", "bridge/links/dead_load_moment", "N m", ("link", "moment_component"),
        "[T, M_y, M_z] at each cut under dead load (M_y sagging positive)")
declare("SpanLinks", "bridge/links/static_moment_envelope", "N m", ("link",),
        "largest static sagging M_y of the same train at each link, over every train position (link influence lines)")
declare("SpanLinks", "bridge/links/static_shear_envelope", "N", ("link",),
        "largest static |V_z| of the same train at each link, over every train position (link influence lines)")
declare("SpanLinks", "bridge/segments/static_moment_envelope", "N m", ("segment",),
        "largest static sagging M_y of the same train at each segment reference point (models/section_forces.py)")
_EN = "EN 1991-2 6.4.6.5(3) (toolbox/design_check.py)"
for _name, _unit, _what in (("design_moment", "N m", "(1 + phi'_dyn + c phi'') x the run's train, sagging M_y"),
                            ("design_hogging_moment", "N m", "(1 + phi'_dyn + c phi'') x the run's train, hogging -M_y"),
                            ("design_shear", "N", "(1 + phi'_dyn + c phi'') x the run's train, |V_z|"),
                            ("lm71_moment", "N m", "Phi alpha LM71, largest sagging M_y (models/lm71.py)"),
                            ("lm71_hogging_moment", "N m", "Phi alpha LM71, largest hogging -M_y"),
                            ("lm71_shear", "N", "Phi alpha LM71, largest |V_z|")):
    declare("SpanLinks", f"bridge/links/{_name}", _unit, ("link",), f"{_EN}: {_what} at each link; attrs Phi, alpha, c_phi2")
metric("SpanLinks", "governs", TEXT, f"{_EN}: 'LM71' when Phi alpha LM71 covers the run's dynamic design effects at "
       "every link and at midspan (every design_ratio <= 1), else 'dynamic'")
metric("SpanLinks", "design_ratio", "-", "largest of the design_ratio_* (the margin: below 1 LM71 governs)")
metric("SpanLinks", "design_ratio_moment", "-", "largest over the links of design_moment / lm71_moment")
metric("SpanLinks", "design_ratio_hogging", "-", "largest over the links of design_hogging_moment / lm71_hogging_moment")
metric("SpanLinks", "design_ratio_shear", "-", "largest over the links of design_shear / lm71_shear")
metric("SpanLinks", "design_ratio_deflection", "-", "design_deflection / lm71_deflection (midspan)")
metric("SpanLinks", "design_moment", "N m", "largest over the links of bridge/links/design_moment")
metric("SpanLinks", "lm71_moment", "N m", "largest over the links of bridge/links/lm71_moment")
metric("SpanLinks", "design_deflection", "m", "max_deflection + c phi'' static_deflection (midspan)")
metric("SpanLinks", "lm71_deflection", "m", "Phi alpha LM71 midspan deflection (midspan influence line)")
metric("SpanLinks", "phi_irregularity", "-", "EN 1991-2 Annex C phi'' at the run's speed (c = 1/2 with Phi2, 1 with Phi3)")
metric("SpanLinks", "dynamic_factor_phi", "-", "Phi2 or Phi3 of the design envelope (en1991.phi)")
metric("SpanLinks", "max_moment", "N m", "largest train-induced sagging M_y over the links and the segment "
       "reference points (models/section_forces.py)")
metric("SpanLinks", "max_hogging_moment", "N m", "largest train-induced hogging moment -M_y over the links and the "
       "reference points (continuous girders: over the intermediate bearings)")
metric("SpanLinks", "max_shear", "N", "largest train-induced |V_z| in the links")
metric("SpanLinks", "daf_moment", "-", "max_moment / the static one of the same train (link influence lines)")
metric("SpanLinks", "daf_shear", "-", "max_shear / the static one of the same train (link influence lines)")
_FATIGUE = "toolbox/fatigue.py, rainflow ASTM E1049-85 of M_y at the link with the largest M_y range"
metric("SpanLinks", "fatigue_dynamic_factor", "-", f"{_FATIGUE}: largest rainflow range / the static range of the same "
       "train there (bridge/links/static_moment_envelope; EN 1991-2 6.4.6.6); NaN before the whole crossing")
metric("SpanLinks", "max_stress_range", "Pa", f"{_FATIGUE}: largest rainflow range of M_y / W (W = "
       "fatigue.section_modulus; NaN without it)")
metric("SpanLinks", "fatigue_damage", "-", f"{_FATIGUE}: Palmgren-Miner damage of the run's cycles of M_y / W, EN "
       "1993-1-9 detail fatigue.detail with gamma_Ff = 1.0, gamma_Mf = 1.35 (NaN without fatigue.section_modulus)")
