"""The outputs and metrics that ``bridgetrain.studies.tbi`` writes (its declarations, importing no code)."""
from bridgetrain.declarations import declare

declare("tbi study", "study/tbi/braking_force", "N", (), "EN 1991-2 6.5.3 braking force 20 kN/m x loaded length "
        "(at most 6000 kN)")
declare("tbi study", "study/tbi/traction_force", "N", (), "EN 1991-2 6.5.3 traction force 33 kN/m x loaded length "
        "(at most 1000 kN)")
declare("tbi study", "study/tbi/compression_utilisation", "-", ("run",),
        "max_rail_stress_compression / 72 MPa (EN 1991-2 6.5.4.5.1), per run in the summary's order")
declare("tbi study", "study/tbi/tension_utilisation", "-", ("run",),
        "max_rail_stress_tension / 92 MPa (EN 1991-2 6.5.4.5.1)")
