"""The outputs and metrics that ``bridgetrain.tbi_run`` writes (its declarations, importing no code)."""
from bridgetrain.declarations import declare, metric

_OWNER = "TrackBridgeRun"
declare(_OWNER, "track/rail/x", "m", ("rail_node",), "x of the rail nodes of the track-bridge interaction model "
        "(bridge from 0 to its length, embankments beyond)")
declare(_OWNER, "track/rail/axial_force", "N", ("rail_node",), "additional axial force of both rails of the track, "
        "tension positive (UIC 774-3 / EN 1991-2 6.5.4; models/track_bridge.py)")
declare(_OWNER, "track/rail/stress_additional", "Pa", ("rail_node",), "additional rail stress N / (2 A), tension "
        "positive (EN 1991-2 6.5.4.5.1)")
declare(_OWNER, "track/rail/displacement", "m", ("rail_node",), "longitudinal rail displacement")
declare(_OWNER, "track/rail/relative_displacement", "m", ("rail_node",),
        "rail displacement relative to what it rests on (deck or embankment)")
declare(_OWNER, "bridge/supports/tbi_force", "N", ("fixed_line",),
        "longitudinal force of each deck's fixed bearing line on its substructure (+x) in the track-bridge "
        "interaction load case (one per deck: fixed_line)")
declare(_OWNER, "bridge/supports/tbi_deck_end_displacement", "m", ("deck_end",),
        "longitudinal displacement of each deck end relative to the abutment or the adjacent deck (EN 1991-2 "
        "6.5.4.5.2(1)); attr names")
metric(_OWNER, "max_rail_stress_compression", "Pa", "largest additional compressive rail stress (positive; EN 1991-2 "
       "6.5.4.5.1: 72 MPa)")
metric(_OWNER, "max_rail_stress_tension", "Pa", "largest additional tensile rail stress (EN 1991-2 6.5.4.5.1: 92 MPa)")
metric(_OWNER, "support_share", "-", "share of the applied longitudinal force taken by the fixed bearings")
metric(_OWNER, "rail_share", "-", "share of the applied longitudinal force the rail carries off the bridge "
       "(embankments and beyond)")
metric(_OWNER, "tbi_equilibrium_error", "-", "|bearings + embankment resistance + rail end forces - applied| / applied")
