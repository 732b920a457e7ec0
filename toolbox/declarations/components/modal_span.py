"""The outputs and metrics that ``bridgetrain.components.modal_span`` writes (its declarations, importing no code)."""
from bridgetrain.declarations import metric

# the modal runs' metric (written by toolbox/modal_run.py, for the modal span)
metric("ModalSpan", "modes", "-", "number of modes of the modal span (bridge.model = 'modal')")
