"""The output catalogue: every dataset a run or a study writes and every per-run metric, with
its unit (SI), dimension names and description, declared by the component (or study) that
writes it. The HDF5 writer takes units and descriptions from here and refuses a dataset or a
metric that is not declared; ``docs/outputs.md`` is generated from it
(``python -m bridgetrain.catalogue > docs/outputs.md``).

A path may hold one ``{name}`` placeholder for a family of groups (e.g. the connection kinds
under ``train/connections/{kind}/force``); an exact path is looked up before the patterns.
"""
from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np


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


def lookup(path: str) -> Output:
    """The declaration of a dataset path (exact, else the first matching pattern); KeyError if none."""
    found = _find(path)
    if found is None:      # maybe declared by a module not imported yet
        load_all()
        found = _find(path)
    if found is not None:
        return found
    raise KeyError(f"dataset {path!r} is not in the output catalogue (toolbox/catalogue.py)")


def _find(path: str) -> Output | None:
    if path in OUTPUTS and "{" not in path:
        return OUTPUTS[path]
    matches = [out for regex, out in _PATTERNS if regex.match(path)]
    if matches:   # the most specific pattern (most literal characters) wins
        return max(matches, key=lambda o: len(re.sub(r"{[a-z_]+}", "", o.path)))
    return None


def metric_unit(name: str) -> str:
    """The unit of summary metric ``name`` (TEXT for a word); KeyError if it is not declared."""
    load_all()
    if name not in METRICS:
        raise KeyError(f"metric {name!r} is not in the output catalogue (toolbox/catalogue.py)")
    return METRICS[name].unit


def series(path: str, data, attrs: dict | None = None, description: str | None = None):
    """A Series of the declared dataset ``path``: unit, description and time axis from the catalogue."""
    from bridgetrain.result import Series

    out = lookup(path)
    return Series(np.asarray(data), out.unit, description or out.description, dict(attrs or {}), out.time_axis)


declare("Result", "time", "s", ("time",), "output times (the dimension scale of every time series)")


def load_all() -> None:
    """Import every module that declares outputs (components, studies)."""
    import bridgetrain.components  # noqa: F401
    import bridgetrain.components.rail_track  # noqa: F401
    import bridgetrain.fatigue  # noqa: F401
    import bridgetrain.solver_settings  # noqa: F401
    import bridgetrain.studies  # noqa: F401
    import bridgetrain.tbi_crossing  # noqa: F401
    import bridgetrain.tbi_run  # noqa: F401


def markdown() -> str:
    """The catalogue as the Markdown of docs/outputs.md."""
    load_all()
    lines = ["# Outputs", "",
             "Generated from the output catalogue (`toolbox/catalogue.py`) by "
             "`python -m bridgetrain.catalogue > docs/outputs.md`; every dataset a run or study writes is here.",
             "Paths are relative to `/runs/<name>/` (study outputs: to `/study/`); `{kind}` stands for a family.",
             "", "## Datasets", "", "| path | unit | dimensions | written by | meaning |", "| --- | --- | --- | --- | --- |"]
    for out in sorted(OUTPUTS.values(), key=lambda o: o.path):
        lines.append(f"| `{out.path}` | {out.unit or '-'} | {', '.join(out.dims) or 'scalar'} | {out.owner} | "
                     f"{out.description} |")
    lines += ["", "## Summary metrics (`/summary/`, one entry per run)", "", "| metric | unit | computed by | meaning |",
              "| --- | --- | --- | --- |"]
    # by owner (the module that declares it: the same text whatever imported what first), then as declared
    for _, m in sorted(enumerate(METRICS.values()), key=lambda im: (im[1].owner, im[0])):
        lines.append(f"| `{m.name}` | {m.unit} | {m.owner} | {m.description} |")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":   # run as a script: use the imported module, where the declarations land
    from bridgetrain import catalogue as _catalogue
    print(_catalogue.markdown(), end="")
