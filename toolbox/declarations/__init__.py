"""The output declarations: every dataset a run or a study writes and every per-run metric, with
its unit (SI), dimension names, description and owner (the component or study that writes it).

This package holds the declaration machinery (``Output``, ``Metric``, ``declare``, ``metric``
and the registries ``OUTPUTS``, ``METRICS``) and, in its submodules, the declarations
themselves: one module per declaring code module, at the mirrored path
(``bridgetrain.components.span`` -> ``bridgetrain.declarations.components.span``,
``bridgetrain.studies.hslm`` -> ``bridgetrain.declarations.studies.hslm``). A declaration module
imports nothing but this machinery, so the output catalogue (``toolbox/catalogue.py``) collects
every declaration without importing a component, a study or the solver; the code module imports
its declaration module (and the tables its declarations are made from, e.g. a study's metrics).
The element families declare their outputs themselves (``nonlinear/families.py``).

A path may hold one ``{name}`` placeholder for a family of groups (e.g. the connection kinds
under ``train/connections/{kind}/force``); ``find`` looks an exact path up before the patterns.
"""
from __future__ import annotations

import re
from dataclasses import dataclass


@dataclass(frozen=True)
class Output:
    """One dataset: path (relative to the run group, or to /study/ for study outputs), unit,
    dimension names (first "time" for time series), meaning, and who writes it."""

    path: str
    unit: str
    dims: tuple
    description: str
    owner: str

    @property
    def time_axis(self) -> bool:
        """Whether the dataset is a time series (first dimension ``time``)."""
        return bool(self.dims) and self.dims[0] == "time"


TEXT = "text"     # the unit of a text metric (a word per run, e.g. which load model governs)


@dataclass(frozen=True)
class Metric:
    """One per-run summary metric: name, unit (TEXT: a string per run, not a number), meaning,
    who computes it."""

    name: str
    unit: str
    description: str
    owner: str


OUTPUTS: dict[str, Output] = {}
METRICS: dict[str, Metric] = {}
_PATTERNS: list[tuple[re.Pattern, Output]] = []


def declare(owner: str, path: str, unit: str, dims: tuple, description: str) -> Output:
    """Declare a dataset (idempotent for the same declaration)."""
    out = Output(path, unit, tuple(dims), description, owner)
    if path in OUTPUTS and OUTPUTS[path] != out:
        raise ValueError(f"output {path!r} declared twice, differently ({OUTPUTS[path].owner}, {owner})")
    OUTPUTS[path] = out
    if "{" in path:
        regex = re.escape(path).replace(r"\{", "{").replace(r"\}", "}")
        regex = re.sub(r"{[a-z_]+}", r"[A-Za-z0-9_]+", regex)
        _PATTERNS.append((re.compile(f"^{regex}$"), out))
    return out


def metric(owner: str, name: str, unit: str, description: str) -> Metric:
    """Declare a per-run summary metric."""
    m = Metric(name, unit, description, owner)
    if name in METRICS and METRICS[name] != m:
        raise ValueError(f"metric {name!r} declared twice, differently")
    METRICS[name] = m
    return m


def find(path: str) -> Output | None:
    """The declaration of a dataset path among those made so far: exact, else the most specific
    matching pattern (most literal characters); None if none."""
    if path in OUTPUTS and "{" not in path:
        return OUTPUTS[path]
    matches = [out for regex, out in _PATTERNS if regex.match(path)]
    if matches:
        return max(matches, key=lambda o: len(re.sub(r"{[a-z_]+}", "", o.path)))
    return None


declare("Result", "time", "s", ("time",), "output times (the dimension scale of every time series)")
