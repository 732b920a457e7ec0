"""The outputs and metrics that ``bridgetrain.components.elements`` writes (its declarations, importing no code)."""
from bridgetrain.declarations import declare, metric

declare("GapElements", "train/connections/coupler_gap/force", "N", ("time", "element"),
        "coupler slack: gap element force on its second body (attr body1) along the element axis")
declare("GapElements", "train/connections/coupler_gap/coordinate", "m", ("time", "element"),
        "coupler slack: relative coordinate of the gap element")
metric("FrictionElements", "wedge_slip_share", "-", "share of the time the friction wedges slide (mean over the wedges; "
       "NaN without wedge friction)")
