"""The outputs and metrics that ``bridgetrain.components.moving_forces`` writes (its declarations, importing no code)."""
from bridgetrain.declarations import declare, metric

declare("TrainMotion", "train/position", "m", ("time",), "x of the first axle from the span start")
declare("TrainMotion", "train/speed", "m s-1", ("time",), "train speed")
declare("TrainMotion", "train/axle_positions", "m", ("axle",), "axle positions behind the first axle")
declare("TrainMotion", "train/axle_loads", "N", ("axle",), "axle loads")
metric("TrainMotion", "max_coupler_force", "N", "largest |coupler tension or compression| (NaN without couplers)")
