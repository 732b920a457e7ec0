"""One output dataset of a run or a study: values with SI units, meaning and attributes (the
``Series`` that ``Result.datasets`` holds and ``catalogue.series`` makes; a module of its own so
the catalogue makes one without importing the result and its writer)."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass
class Series:
    """One output dataset: values, SI units, meaning and extra attributes (e.g. ``names``)."""

    data: np.ndarray
    units: str
    description: str = ""
    attrs: dict = field(default_factory=dict)
    time_axis: bool = True  # first dimension is the time axis
