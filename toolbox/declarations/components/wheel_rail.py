"""The outputs and metrics that ``bridgetrain.components.wheel_rail`` writes (its declarations, importing no code)."""
from bridgetrain.declarations import declare, metric

declare("WheelRailContact", "train/wheels/normal_force", "N", ("time", "wheel"),
        "vertical wheel-rail contact force Q; attr names")
declare("WheelRailContact", "train/wheels/static_normal_force", "N", ("wheel",), "Q at the static equilibrium; attr names")
declare("WheelRailContact", "train/wheels/lift", "m", ("time", "wheel"),
        "gap between wheel and rail, > 0 when the wheel is off the rail; attr names")
declare("WheelRailContact", "train/wheels/lateral_force", "N", ("time", "wheel"),
        "lateral force Y of the rail on the wheel, +y: its share of the wheelset's creep force (by Q^(2/3)) "
        "plus, with a wheel profile, the lateral part of its tread normal force and its flange force; attr names")
declare("ProfileContact", "train/wheels/flange_force", "N", ("time", "wheel"),
        "flange contact force of the rail on the wheel, towards the track centre (>= 0); attr names")
declare("ProfileContact", "train/wheels/tread_lateral_force", "N", ("time", "wheel"),
        "lateral part of the tread normal force (N tan a) and of the contact-angle spin force on the wheel, +y; attr names")
declare("WheelRailContact", "track/irregularity/x", "m", ("track_point",), "x of the track irregularity grid; attrs spectrum, seed, wavelengths [m]")
declare("WheelRailContact", "track/irregularity/vertical", "m", ("track_point", "rail"), "vertical irregularity of the left and right rail, up +")
declare("WheelRailContact", "track/irregularity/lateral", "m", ("track_point", "rail"), "lateral irregularity of the left and right rail, +y")
declare("WheelRailContact", "track/irregularity/cross_level", "m", ("track_point",), "cross level z_left - z_right")
declare("WheelRailContact", "track/irregularity/gauge", "m", ("track_point",), "gauge deviation y_left - y_right")
metric("WheelRailContact", "max_wheel_unloading", "-", "largest (Q0 - Q) / Q0 of any wheel")
metric("WheelRailContact", "max_Y_over_Q", "-", "largest |Y| / Q of any wheel while Q > 0.1 Q0")
metric("ProfileContact", "nadal_limit", "-", "Nadal's Y/Q limit (tan g - mu) / (1 + mu tan g), g the wheel profile's "
       "largest flange contact angle, mu the wheel-rail friction")
metric("ProfileContact", "flange_angle", "rad", "largest contact angle of the wheel profile on the rail (the flange's)")
