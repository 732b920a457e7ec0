"""The outputs and metrics that ``bridgetrain.tbi_crossing`` writes (its declarations, importing no code)."""
from bridgetrain.declarations import declare

_OWNER = "TrackBridgeCrossing"
declare(_OWNER, "track/rail/instant_time", "s", ("tbi_time",), "time of each instant of the crossing stepped "
        "through the track-bridge interaction model (the tbi_time axis)")
declare(_OWNER, "track/rail/stress_envelope", "Pa", ("rail_node", "bound"), "smallest and largest additional rail "
        "stress over the crossing's instants (track-bridge interaction of the train's own wheel forces)")
declare(_OWNER, "bridge/supports/tbi_force_history", "N", ("tbi_time", "fixed_line"),
        "longitudinal force of each fixed bearing line on its substructure (+x) at each instant of the crossing "
        "(track-bridge interaction)")
declare(_OWNER, "track/rail/applied_force", "N", ("tbi_time",), "sum of the train's longitudinal wheel forces on the "
        "modelled track (+x) at each instant")
