"""The outputs and metrics that ``bridgetrain.components.vehicles`` writes (its declarations, importing no code)."""
from bridgetrain.declarations import declare

declare("Vehicles", "train/bodies/displacement", "m", ("time", "body", "component"),
        "COG displacement from the static equilibrium, global x,y,z (x relative to the nominal travel); attr names")
declare("Vehicles", "train/bodies/rotation", "rad", ("time", "body", "component"),
        "Tait-Bryan rotations x,y,z from the static equilibrium; attr names")
declare("Vehicles", "train/bodies/velocity", "m s-1", ("time", "body", "component"),
        "COG velocity, global x,y,z (x: the train's speed included); attr names")
declare("Vehicles", "train/bodies/acceleration", "m s-2", ("time", "body", "component"),
        "COG acceleration, global x,y,z; attr names")
declare("Vehicles", "train/connections/{kind}/force", "N", ("time", "element", "component"),
        "force of a linear connection on its first body (attr body0), axes of that body; total (static included); "
        "for a rigid one (a rigid cargo) the carried part's Newton-Euler load m (g - a)")
declare("Vehicles", "train/connections/{kind}/moment", "N m", ("time", "element", "component"),
        "moment of a linear connection on its first body (attr body0), axes of that body, about the connection point")
declare("Vehicles", "train/couplers/force", "N", ("time", "coupler"),
        "coupler force, longitudinal, tension positive (with clearances: slack and draft gear); attr names")
