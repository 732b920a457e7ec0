"""The outputs and metrics that ``bridgetrain.crossing`` writes (its declarations, importing no code).

COMPLETE: the metric's word for a complete crossing."""
from bridgetrain.declarations import TEXT, metric

COMPLETE = "complete"

metric("Span", "crossing", TEXT, f"'{COMPLETE}', or why the dynamic ratios are NaN (toolbox/crossing.py)")
