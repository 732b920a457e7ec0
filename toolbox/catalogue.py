"""The output catalogue: every dataset a run or a study writes and every per-run metric, with
its unit (SI), dimension names and description, declared by the component (or study) that
writes it. The HDF5 writer takes units and descriptions from here and refuses a dataset or a
metric that is not declared; ``docs/outputs.md`` is generated from it
(``python -m bridgetrain.catalogue > docs/outputs.md``).

The declarations live in the declaration modules (``toolbox/declarations/``: one per
declaring module, at the mirrored path, importing nothing but the declaration machinery) and in the element
families (``nonlinear/families.py``); ``load_all`` imports those only, so collecting the catalogue
imports no component, no study and no solver. A path may hold one ``{name}`` placeholder for a
family of groups (e.g. the connection kinds under ``train/connections/{kind}/force``); an exact
path is looked up before the patterns.
"""
from __future__ import annotations

import numpy as np

# the declaration machinery and the registries, re-exported (the catalogue's names since it began)
from bridgetrain.declarations import (  # noqa: F401
    _PATTERNS,
    METRICS,
    OUTPUTS,
    TEXT,
    Metric,
    Output,
    declare,
    find,
    metric,
)
from bridgetrain.series import Series


def lookup(path: str) -> Output:
    """The declaration of a dataset path (exact, else the first matching pattern); KeyError if none."""
    found = find(path)
    if found is None:      # maybe declared by a module not imported yet
        load_all()
        found = find(path)
    if found is not None:
        return found
    raise KeyError(f"dataset {path!r} is not in the output catalogue (toolbox/catalogue.py)")


def metric_unit(name: str) -> str:
    """The unit of summary metric ``name`` (TEXT for a word); KeyError if it is not declared."""
    load_all()
    if name not in METRICS:
        raise KeyError(f"metric {name!r} is not in the output catalogue (toolbox/catalogue.py)")
    return METRICS[name].unit


def series(path: str, data, attrs: dict | None = None, description: str | None = None):
    """A Series of the declared dataset ``path``: unit, description and time axis from the catalogue."""
    out = lookup(path)
    return Series(np.asarray(data), out.unit, description or out.description, dict(attrs or {}), out.time_axis)


def load_all() -> None:
    """Import every declaration module and the element families (whose outputs their families
    declare, nonlinear/families.py): no component, study or solver. The order is the one the
    metrics of one owner appear in (docs/outputs.md lists them by owner, then as declared)."""
    # first, as in a run (components/span.py imports crossing): the Span's crossing metric leads its metrics
    import bridgetrain.declarations.crossing  # noqa: F401

    # isort: split
    import bridgetrain.declarations.components.drive  # noqa: F401
    import bridgetrain.declarations.components.elements  # noqa: F401
    import bridgetrain.declarations.components.links  # noqa: F401
    import bridgetrain.declarations.components.modal_span  # noqa: F401
    import bridgetrain.declarations.components.moving_forces  # noqa: F401
    import bridgetrain.declarations.components.rail_track  # noqa: F401
    import bridgetrain.declarations.components.span  # noqa: F401
    import bridgetrain.declarations.components.vehicles  # noqa: F401
    import bridgetrain.declarations.components.wheel_rail  # noqa: F401
    import bridgetrain.declarations.fatigue  # noqa: F401
    import bridgetrain.declarations.solver_settings  # noqa: F401
    import bridgetrain.declarations.studies.accelerating  # noqa: F401
    import bridgetrain.declarations.studies.braking  # noqa: F401
    import bridgetrain.declarations.studies.hslm  # noqa: F401
    import bridgetrain.declarations.studies.irregularity  # noqa: F401
    import bridgetrain.declarations.studies.resonance  # noqa: F401
    import bridgetrain.declarations.studies.tbi  # noqa: F401
    import bridgetrain.declarations.tbi_crossing  # noqa: F401
    import bridgetrain.declarations.tbi_run  # noqa: F401
    from bridgetrain.nonlinear.families import load_families

    load_families()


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
