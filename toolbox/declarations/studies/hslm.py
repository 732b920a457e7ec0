"""The outputs and metrics that ``bridgetrain.studies.hslm`` writes (its declarations, importing no code).

METRICS: the metrics the study tabulates per train and speed."""
from bridgetrain.declarations import declare

METRICS = {"max_acceleration_en1990": "m s-2", "max_deflection": "m", "daf": "-", "daf_moment": "-", "daf_shear": "-"}

declare("hslm study", "study/hslm/speeds", "m s-1", ("speed",),
        "speeds of the study: the grid and the refined speeds of every train")
declare("hslm study", "study/hslm/trains", "-", ("train",), "index of each HSLM train; attr names")
for _m, _u in METRICS.items():
    declare("hslm study", f"study/hslm/{_m}", _u, ("train", "speed"),
            f"{_m} of every train at every speed, NaN where the train has no run; attr trains")
    declare("hslm study", f"study/hslm/envelope/{_m}", _u, ("speed",),
            f"{_m}: largest over the trains at each speed (a train without a run there: interpolated between its runs)")
    declare("hslm study", f"study/hslm/envelope/{_m}_train", "-", ("speed",),
            f"index (attr trains) of the train giving the envelope of {_m} at each speed, -1 none")
    declare("hslm study", f"study/hslm/governing/{_m}", _u, (),
            f"{_m}: largest of the study; attrs train, speed [m/s], run")
