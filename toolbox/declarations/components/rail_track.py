"""The outputs and metrics that ``bridgetrain.components.rail_track`` writes (its declarations, importing no code)."""
from bridgetrain.declarations import declare, metric

_OWNER = "RailCoupling"
declare(_OWNER, "track/rail/force_on_span", "N", ("time",), "longitudinal force of the rail on the span through the "
        "track's resistance (+x; track.rail_coupling)")
declare(_OWNER, "track/rail/wheel_force", "N", ("time",), "sum of the wheels' longitudinal forces on the rail over "
        "the modelled track (+x; track.rail_coupling)")
declare(_OWNER, "track/rail/coupled_x", "m", ("rail_element",), "x of the rail elements' midpoints (track.rail_coupling)")
declare(_OWNER, "track/rail/coupled_stress_envelope", "Pa", ("rail_element", "bound"), "smallest and largest additional "
        "rail stress N / (2 A) of every rail element over the run (tension +; track.rail_coupling)")
metric(_OWNER, "max_rail_stress_coupled", "Pa", "largest |additional rail stress| over the run (track.rail_coupling)")
metric(_OWNER, "max_rail_force_on_span", "N", "largest |longitudinal force of the rail on the span| over the run "
       "(track.rail_coupling: braking and traction, and the rail's restraint of the deck's upper surface when the "
       "vertical load turns the deck ends)")
