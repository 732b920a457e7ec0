"""The outputs and metrics that ``bridgetrain.studies.accelerating`` writes (its declarations, importing no code)."""
from bridgetrain.declarations import declare

declare("accelerating study", "study/en1991/traction_force", "N", (),
        "EN 1991-2 6.5.3: 33 kN/m x loaded length (the girder whose bearings take it, <= 1000 kN)")
