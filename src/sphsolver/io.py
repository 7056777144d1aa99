"""CF-style NetCDF output through xarray (design.md, 'Results files').

Every variable carries ``units`` (UDUNITS spelling) and ``long_name``; global
attributes hold ``Conventions``, ``title``, ``source`` (package and version),
``history`` and the run's parameters as flat scalars.  Files are written
atomically: to a temporary file in the target folder, then renamed, so that an
interrupted run never leaves a file that looks complete.
"""

import contextlib
import datetime as _dt
import os
import tempfile

import numpy as np

from . import __version__


def flat_attrs(params):
    """Parameters as NetCDF-safe scalars (bool -> int, None -> '', lists -> str)."""
    out = {}
    for k, v in params.items():
        if isinstance(v, (bool, np.bool_)):
            v = int(v)
        elif v is None:
            v = ""
        elif isinstance(v, (list, tuple, dict)):
            v = str(v)
        elif isinstance(v, np.generic):
            v = v.item()
        out[k] = v
    return out


def global_attrs(title, params):
    now = _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")
    attrs = {"Conventions": "CF-1.8", "title": title,
             "source": f"sphsolver {__version__}", "sphsolver_version": __version__,
             "history": f"{now}: created by sphsolver {__version__} with "
                        + ", ".join(f"{k}={v}" for k, v in params.items())}
    attrs.update(flat_attrs(params))
    return attrs


def encoding_for(ds, compress=("particle",)):
    """Per-dtype fill values; zlib compression for variables on the given dims."""
    enc = {}
    for name, var in ds.variables.items():
        e = {}
        if var.dtype.kind == "f":
            e["_FillValue"] = np.nan if name not in ds.coords else None
        elif var.dtype.kind in "iu":
            e["_FillValue"] = None
        if any(d in var.dims for d in compress):
            e.update(zlib=True, complevel=4)
        enc[name] = e
    return enc


@contextlib.contextmanager
def _atomic(path, suffix):
    """Yield a temporary path beside ``path``; rename it to ``path`` on success."""
    path = os.fspath(path)
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=".tmp_", suffix=suffix, dir=folder)
    os.close(fd)
    try:
        yield tmp
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def write_atomic(ds, path, compress=("particle",)):
    """Write ds to path via a temporary file and os.replace."""
    with _atomic(path, ".nc") as tmp:
        ds.to_netcdf(tmp, encoding=encoding_for(ds, compress))


def save_npz_atomic(path, arrays):
    """Checkpoint: plain arrays in an .npz (never pickled objects), written atomically."""
    with _atomic(path, ".npz") as tmp, open(tmp, "wb") as f:
        np.savez(f, **arrays)


def load_npz(path):
    with np.load(path, allow_pickle=False) as z:
        return {k: z[k] for k in z.files}
