"""Results and study files for the tools engineers use: an xarray DataTree of the whole file
and a pandas DataFrame of the summary (optional extra ``bridgetrain[xarray]``: xarray, h5netcdf,
pandas). The file stays a plain HDF5 file; every axis of every dataset is a named netCDF
dimension (hdf5io._dimension_scale) with units and descriptions as attributes."""
from __future__ import annotations

EXTRA = "install the optional extra: pip install 'bridgetrain[xarray]'"


def _need(module: str):
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError:
        raise ImportError(f"{module} is needed for this ({EXTRA})") from None


def open_results(path):
    """The whole results or study file as an ``xarray.DataTree`` (lazy; h5netcdf engine):
    ``tree["runs/<name>/bridge/midspan"]`` has dimensions (time, component), units in attrs."""
    xr = _need("xarray")
    _need("h5netcdf")
    return xr.open_datatree(str(path), engine="h5netcdf")


def summary_table(path):
    """The /summary/ table as a ``pandas.DataFrame``: one row per run (index: run name), one
    column per metric; ``df.attrs["units"]`` maps each column to its unit (SI)."""
    pd = _need("pandas")
    from bridgetrain.hdf5io import damaged_file_guard, open_results as open_h5

    with damaged_file_guard(path), open_h5(path) as f:
        s = f["summary"]
        columns, units = {}, {}
        for key in s:
            data = s[key][()]
            if data.dtype.kind in "SO":
                data = s[key].asstr()[()]
            columns[key] = data
            units[key] = s[key].attrs.get("units", "")
        index = columns.pop("run")
        units.pop("run")
    df = pd.DataFrame(columns, index=pd.Index(index, name="run"))
    df.attrs["units"] = units
    return df
