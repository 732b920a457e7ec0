"""The outputs and metrics that ``bridgetrain.components.drive`` writes (its declarations, importing no code)."""
from bridgetrain.declarations import declare

declare("LongitudinalDrive", "train/acceleration", "m s-2", ("time",),
        "train acceleration: mean x-acceleration of the wheelsets (negative = braking)")
declare("LongitudinalDrive", "train/axles/speed", "m s-1", ("time", "wheelset"), "x-velocity of each wheelset; attr names")
declare("LongitudinalDrive", "train/brakes/force", "N", ("time", "wheelset"),
        "brake force of each axle (against the motion; on the wheelset at rail level, reversed on the rail)")
declare("LongitudinalDrive", "train/brakes/adhesion_use", "-", ("time", "wheelset"),
        "brake force / (wheel-rail friction x axle load): > 1 means the wheel would slide")
declare("LongitudinalDrive", "train/traction/force", "N", ("time",), "tractive force at the head of the train")
declare("LongitudinalDrive", "train/traction/axle_force", "N", ("time", "wheelset"),
        "tractive force of each locomotive wheelset at its contact (0 for wagons; the rail gets the reverse)")
declare("LongitudinalDrive", "train/traction/adhesion_use", "-", ("time", "wheelset"),
        "tractive force / (wheel-rail friction x static axle load): 1 = the adhesion limit")
declare("LongitudinalDrive", "train/brakes/application_time", "s", (), "time the brake was applied (inf: never)")

declare("PrescribedDrive", "train/axles/drive_force", "N", ("time", "wheelset"),
        "longitudinal force at each wheelset's wheel-rail contact that keeps the prescribed speed "
        "profile (m_i a plus, on the driven head axles, the driving constraints' force; reversed on the rail); attr names")
