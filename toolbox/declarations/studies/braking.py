"""The outputs and metrics that ``bridgetrain.studies.braking`` writes (its declarations, importing no code)."""
from bridgetrain.declarations import declare

declare("braking study", "study/en1991/braking_force", "N", (), "EN 1991-2 6.5.3: 20 kN/m x loaded length (the girder whose bearings take it, <= 6000 kN)")
declare("braking study", "study/bearing_longitudinal_ratio", "-", ("run",),
        "peak |sum of longitudinal bearing forces| / EN braking force, per run (summary order)")
