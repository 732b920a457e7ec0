"""bridgetrain: coupled spatial vibrations of a railway bridge span and a train, on Exudyn.

Quick use::

    import bridgetrain as bt
    case = bt.Case.default()                      # or bt.Case.from_toml("my_bridge.toml")
    result = bt.run(case)                         # one crossing
    result.save("crossing.h5")
"""
from bridgetrain._version import __version__
from bridgetrain.case import Case
from bridgetrain.errors import ConfigError, ParameterError, SolverError


def run(case, name: str = "run", progress=None):
    """Simulate one crossing (see ``bridgetrain.simulation.run``)."""
    from bridgetrain.simulation import run as _run
    return _run(case, name=name, progress=progress)


def open_results(path):
    """The whole results or study file as an xarray DataTree (extra ``bridgetrain[xarray]``)."""
    from bridgetrain.tables import open_results as _open
    return _open(path)


def summary_table(path):
    """The file's /summary/ as a pandas DataFrame, units in ``df.attrs["units"]`` (extra ``[xarray]``)."""
    from bridgetrain.tables import summary_table as _table
    return _table(path)


__all__ = ["Case", "run", "open_results", "summary_table", "ConfigError", "ParameterError", "SolverError",
           "__version__"]
