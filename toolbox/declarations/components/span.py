"""The outputs and metrics that ``bridgetrain.components.span`` writes (its declarations, importing no code)."""
from bridgetrain.declarations import declare, metric

_FROM_DEAD_LOAD = "from the dead-load equilibrium"
for _v, _unit in (("displacement", "m"), ("velocity", "m s-1"), ("acceleration", "m s-2")):
    declare("Span", f"bridge/midspan/{_v}", _unit, ("time", "component"),
            f"{_v} of the span axis point at the (first) span's midspan (attr x [m]), global x,y,z, {_FROM_DEAD_LOAD}"
            + ("; attr en1990_cutoff_Hz: upper frequency of the EN 1990 A2 range" if _v == "acceleration" else ""))
for _v, _unit in (("displacement", "m"), ("velocity", "m s-1"), ("acceleration", "m s-2")):
    declare("Span", f"bridge/segments/{_v}", _unit, ("time", "segment", "component"),
            f"{_v} of the segment reference points, global x,y,z, {_FROM_DEAD_LOAD}")
for _v, _unit in (("displacement", "m"), ("velocity", "m s-1"), ("acceleration", "m s-2")):
    declare("Span", f"bridge/spans/midspan/{_v}", _unit, ("time", "span", "component"),
            f"{_v} of the span axis point at every span's midspan (bridge/spans/midspan/x), global x,y,z, "
            f"{_FROM_DEAD_LOAD}")
declare("Span", "bridge/spans/midspan/x", "m", ("span",), "x of every span's midspan")
declare("Span", "bridge/spans/length", "m", ("span",), "length of every span between its bearing lines")
declare("Span", "bridge/segments/rotation", "rad", ("time", "segment", "component"),
        f"Tait-Bryan rotations x,y,z of the segments, {_FROM_DEAD_LOAD}")
declare("Span", "bridge/segments/angular_velocity", "rad s-1", ("time", "segment", "component"),
        "angular velocity of the segments, global x,y,z")
declare("Span", "bridge/segments/angular_acceleration", "rad s-2", ("time", "segment", "component"),
        "angular acceleration of the segments, global x,y,z")
declare("Span", "bridge/segments/x", "m", ("segment",), "x of the segment reference points")
declare("Span", "bridge/segments/deflection_envelope", "m", ("segment", "extreme"),
        "smallest (down) and largest (up) vertical displacement z of every segment reference point over the run "
        "(of bridge/segments/displacement; kept when a study leaves the history out)")
declare("Bearings", "bridge/supports/force", "N", ("time", "bearing", "component"),
        "bearing force on the span, global x,y,z, train-induced (dead-load reaction subtracted); attr names")
declare("Bearings", "bridge/supports/friction_force", "N", ("time", "sliding_bearing"),
        "friction force on the span along x in the free-end bearings (sticking from the dead-load state); attr names")
declare("Bearings", "bridge/supports/longitudinal_force", "N", ("time",),
        "sum of the longitudinal (x) forces of all bearings on the span, train-induced (fixed bearing + free-end friction)")
declare("Bearings", "bridge/supports/dead_load_force", "N", ("bearing", "component"),
        "bearing force on the span under dead load; attr names")
declare("Span", "bridge/deck/x", "m", ("deck_point",),
        "x of the deck points on the track line (toolbox/deck_acceleration.py: 4 per segment, every span)")
declare("Span", "bridge/deck/acceleration", "m s-2", ("time", "deck_point"),
        "vertical acceleration of the deck points on the track line (y = track eccentricity), raw, "
        f"{_FROM_DEAD_LOAD}; attr en1990_cutoff_Hz")
declare("Span", "bridge/deck/acceleration_envelope", "m s-2", ("deck_point",),
        "largest |vertical acceleration| over time at each deck point after the EN 1990 A2 low-pass "
        "(toolbox/signals.py: frequencies up to the upper frequency, attr en1990_cutoff_Hz, pass)")
declare("Span", "bridge/deck/acceleration_envelope_raw", "m s-2", ("deck_point",),
        "largest |vertical acceleration| over time at each deck point, unfiltered")
declare("Span", "bridge/deck/twist", "m", ("time", "twist_base"),
        "EN 1990 A2.4.4.2.2 deck twist over 3 m (toolbox/deck_twist.py): change of the track's cross-level, gauge "
        "(attr) x (phi_x(a + 3) - phi_x(a)), the bases starting at bridge/deck/twist_x, approach and departure "
        "included; train-induced")
declare("Span", "bridge/deck/twist_x", "m", ("twist_base",), "start a of every 3 m twist base along the track")
metric("Span", "max_twist", "m", "largest |bridge/deck/twist| (per 3 m base) of the run's train")
metric("Span", "twist_gauge", "m", "track gauge of the twist: the vehicles' track.gauge, 1.435 m for force trains "
       "unless track.gauge is set")
metric("Span", "lm71_twist", "m", "EN 1990 A2.4.4.2.2(1): largest twist per 3 m base of Phi alpha LM71 on the track "
       "line, approach and departure included (toolbox/design_check.lm71_deck_effects)")
metric("Span", "first_lateral_frequency", "Hz", "first lateral bending frequency of the girder (Euler-Bernoulli, "
       "pinned laterally at the bearing lines; EN 1990 A2.4.4.2.4: >= 1.2 Hz)")
metric("Span", "max_deflection", "m", "largest downward midspan displacement (positive)")
metric("Span", "max_acceleration", "m s-2", "largest |vertical deck acceleration| along the track (raw)")
metric("Span", "max_acceleration_en1990", "m s-2",
       "EN 1990 A2.4.4.2.1: largest |vertical deck acceleration| along the track, every span, after the zero-phase "
       "EN low-pass (frequencies up to max(30 Hz, 1.5 n0, n3) pass; bridge/deck/acceleration_envelope)")
metric("Span", "max_acceleration_en1990_x", "m", "x of max_acceleration_en1990 along the deck")
metric("Span", "max_acceleration_en1990_midspan", "m s-2",
       "|vertical acceleration| at the (first) span's midspan on the span axis after the EN low-pass (for comparison)")
metric("Span", "static_deflection", "m", "static midspan deflection of the same train (influence line of the span model)")
metric("Span", "daf", "-", "max_deflection / static_deflection")
declare("Bearings", "bridge/supports/reaction", "N", ("time", "bearing_line"),
        "vertical reaction of every bearing line on the span (the support shear: the sum of its bearings' z-forces), "
        "train-induced; attr x [m] of the lines")
declare("Bearings", "bridge/supports/static_reaction_envelope", "N", ("bearing_line",),
        "largest static vertical reaction of every bearing line of the same train (influence lines)")
declare("Bearings", "bridge/supports/end_rotation", "rad", ("time", "support_point"),
        "rotation about y of the deck at every segment reference point on a bearing line (attrs x, deck_end: a "
        "girder end), train-induced (EN 1991-2 6.5.4.5.2)")
declare("Bearings", "bridge/supports/deck_end_displacement", "m", ("time", "deck_end", "delta"),
        "EN 1991-2 6.5.4.5.2 [delta_H, delta_V] of the deck's upper surface (taken at the rail height above the "
        "span axis) at every girder end: u_x + phi_y z_top (longitudinal, +x) and u_z (vertical, + up) relative to "
        "the ground, train-induced; attr x")
declare("Bearings", "bridge/bearings/force", "N", ("bearing", "extreme"),
        "vertical force of every bearing on the span with dead load: [min, max] over the run (+ compression; a "
        "negative min is uplift; NaN for a bearing without a vertical axis, a lateral guide); attr names")
metric("Bearings", "max_end_rotation", "rad", "largest |bridge/supports/end_rotation| at a girder end")
metric("Bearings", "max_deck_end_displacement", "m", "largest |delta_H| of bridge/supports/deck_end_displacement")
metric("Bearings", "max_deck_end_vertical", "m", "largest |delta_V| of bridge/supports/deck_end_displacement")
metric("Bearings", "lm71_end_rotation", "rad", "largest |phi_y| at a girder end under alpha LM71 (no Phi, EN 1991-2 "
       "6.5.4.3(2)), toolbox/design_check.lm71_deck_effects")
metric("Bearings", "lm71_deck_end_displacement", "m", "EN 1991-2 6.5.4.5.2: largest |delta_H| of the deck's upper "
       "surface at a girder end under alpha LM71")
metric("Bearings", "lm71_deck_end_vertical", "m", "EN 1991-2 6.5.4.5.2: largest |delta_V| of the deck's upper "
       "surface at a girder end under alpha LM71")
metric("Bearings", "min_bearing_force", "N", "smallest vertical bearing force with dead load over the run and "
       "the bearings (negative: uplift)")
metric("Bearings", "max_support_shear", "N", "largest train-induced vertical reaction of a bearing line (support shear)")
metric("Bearings", "static_support_shear", "N", "largest static reaction of a bearing line of the same train")
metric("Bearings", "daf_support_shear", "-", "largest over the bearing lines of the dynamic / static reaction")
metric("Bearings", "max_bearing_longitudinal", "N", "largest |bridge/supports/longitudinal_force|")
metric("Bearings", "max_bearing_vertical", "N", "largest train-induced vertical force of one bearing")
