"""NumPy files: ``.npy`` (an occupancy array) and ``.npz`` (a whole :class:`GridMap`).

Conventions:

* ``.npy``: a 2D array indexed ``[row, col]``, row 0 at the top. A boolean array is
  the occupancy itself; for integer and float arrays any nonzero value is an obstacle
  (``NaN`` is an error). Other dtypes and object arrays are refused; files are loaded
  with ``allow_pickle=False``. The writer writes the boolean occupancy.
* ``.npz``: the full round trip of a map: arrays ``occupancy`` (bool), optional
  ``cost`` (float, ``inf`` on blocked cells) and ``unknown`` (bool), and scalars
  ``resolution`` (``NaN`` for none), ``origin`` (3 floats) and ``name`` (a string).
  Only ``occupancy`` is required when reading. A map read back keeps its stored
  ``name``, or takes the file stem when the stored name is empty.
"""

from __future__ import annotations

import io
import math
import zipfile
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from navlab.core.errors import InvalidOption, MapFormatError
from navlab.core.grid import GridMap
from navlab.io._common import PathArg, atomic_write, read_bytes

__all__ = [
    "grid_from_arrays",
    "grid_to_arrays",
    "occupancy_from_array",
    "read_npy",
    "read_npz",
    "write_npy",
    "write_npz",
]


def occupancy_from_array(array: ArrayLike, path: PathArg = "<array>") -> NDArray[np.bool_]:
    """Convert a 2D array to occupancy: bool as is, numbers nonzero = obstacle.

    Examples
    --------
    >>> occupancy_from_array([[0, 2], [0.0, -1.5]]).tolist()
    [[False, True], [False, True]]
    >>> occupancy_from_array([[0.0, float("nan")]], "m.npy")
    Traceback (most recent call last):
    ...
    navlab.core.errors.MapFormatError: m.npy: NaN at cell 1,0 (row 0, column 1)

    """
    a = np.asarray(array)
    if a.ndim != 2 or 0 in a.shape:
        raise MapFormatError(path, f"expected a non-empty 2D array, got shape {a.shape}")
    if a.dtype == np.bool_:
        return a
    if not (np.issubdtype(a.dtype, np.integer) or np.issubdtype(a.dtype, np.floating)):
        raise MapFormatError(path, f"expected a bool, integer or float array, got dtype {a.dtype}")
    if np.issubdtype(a.dtype, np.floating):
        nan = np.argwhere(np.isnan(a))
        if len(nan):
            r, c = (int(v) for v in nan[0])
            raise MapFormatError(path, f"NaN at cell {c},{r} (row {r}, column {c})")
    return a != 0


def _load(data: bytes, path: PathArg) -> Any:
    try:
        return np.load(io.BytesIO(data), allow_pickle=False)
    except (ValueError, OSError, EOFError, zipfile.BadZipFile) as exc:
        kind = Path(path).suffix or "NumPy"
        raise MapFormatError(path, f"not a valid {kind} file: {exc}") from None


def read_npy(path: PathArg, *, resolution: float | None = None) -> GridMap:
    """Read a ``.npy`` occupancy array; the map is named after the file stem.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> with tempfile.TemporaryDirectory() as d:
    ...     p = pathlib.Path(d) / "occ.npy"
    ...     np.save(p, np.array([[0, 1], [0, 0]], dtype=np.uint8))
    ...     g = read_npy(p)
    >>> g.name, g.occupancy.tolist()
    ('occ', [[False, True], [False, False]])

    """
    arr = _load(read_bytes(path), path)
    if not isinstance(arr, np.ndarray):
        raise MapFormatError(path, "expected a single array (.npy), found an archive")
    occ = occupancy_from_array(arr, path)
    return GridMap(occ, resolution=resolution, name=Path(path).stem)


def write_npy(grid: GridMap, path: PathArg) -> None:
    """Write the boolean occupancy as a ``.npy`` file (atomically)."""
    buf = io.BytesIO()
    np.save(buf, np.asarray(grid.occupancy, dtype=np.bool_), allow_pickle=False)
    atomic_write({path: buf.getvalue()})


def grid_to_arrays(grid: GridMap) -> dict[str, NDArray[Any]]:
    """Split a map into the arrays of the ``.npz`` layout.

    Examples
    --------
    >>> a = grid_to_arrays(GridMap.from_occupancy([[0, 1]], name="m"))
    >>> sorted(a), float(a["resolution"]), str(a["name"])
    (['name', 'occupancy', 'origin', 'resolution'], nan, 'm')

    """
    arrays: dict[str, NDArray[Any]] = {
        "occupancy": np.asarray(grid.occupancy, dtype=np.bool_),
        "resolution": np.array(math.nan if grid.resolution is None else grid.resolution),
        "origin": np.array(grid.origin, dtype=np.float64),
        "name": np.array(grid.name, dtype=np.str_),
    }
    if grid.cost is not None:
        arrays["cost"] = np.asarray(grid.cost, dtype=np.float64)
    if grid.unknown is not None:
        arrays["unknown"] = np.asarray(grid.unknown, dtype=np.bool_)
    return arrays


def grid_from_arrays(arrays: Mapping[str, NDArray[Any]], path: PathArg = "<arrays>") -> GridMap:
    """Rebuild a map from the ``.npz`` layout (see the module docstring)."""
    if "occupancy" not in arrays:
        raise MapFormatError(path, f"no 'occupancy' array (found {sorted(arrays)})")
    occ = occupancy_from_array(arrays["occupancy"], path)
    kwargs: dict[str, Any] = {}
    for key in ("cost", "unknown"):
        if key in arrays:
            a = np.asarray(arrays[key])
            if a.shape != occ.shape:
                raise MapFormatError(path, f"{key!r} has shape {a.shape}, occupancy {occ.shape}")
            if key == "unknown" and a.dtype != np.bool_:
                raise MapFormatError(path, f"'unknown' must be a bool array, got dtype {a.dtype}")
            if key == "cost" and not np.issubdtype(a.dtype, np.number):
                raise MapFormatError(path, f"'cost' must be numeric, got dtype {a.dtype}")
            kwargs[key] = a
    if "resolution" in arrays:
        r = np.asarray(arrays["resolution"])
        if r.shape != () or not np.issubdtype(r.dtype, np.number):
            raise MapFormatError(path, f"'resolution' must be a number, got {r!r}")
        kwargs["resolution"] = None if math.isnan(float(r)) else float(r)
    if "origin" in arrays:
        o = np.asarray(arrays["origin"])
        if o.shape not in ((2,), (3,)) or not np.issubdtype(o.dtype, np.number):
            raise MapFormatError(path, f"'origin' must be 3 numbers, got {o!r}")
        kwargs["origin"] = tuple(float(v) for v in o)
    if "name" in arrays:
        n = np.asarray(arrays["name"])
        if n.shape != () or n.dtype.kind != "U":
            raise MapFormatError(path, f"'name' must be a string, got {n!r}")
        kwargs["name"] = str(n)
    try:
        return GridMap(occ, **kwargs)
    except InvalidOption as exc:
        raise MapFormatError(path, str(exc)) from None


def read_npz(path: PathArg) -> GridMap:
    """Read a whole map from a ``.npz`` file written by :func:`write_npz`.

    The stored ``name`` is kept; a file without one (or with an empty one) is named
    after its stem.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> g = GridMap.from_occupancy([[0, 1]], cost=[[2.5, 1.0]], resolution=0.1, name="lab")
    >>> with tempfile.TemporaryDirectory() as d:
    ...     write_npz(g, pathlib.Path(d) / "lab.npz")
    ...     back = read_npz(pathlib.Path(d) / "lab.npz")
    >>> back.name, back.resolution, back.cost.tolist()
    ('lab', 0.1, [[2.5, inf]])

    """
    loaded = _load(read_bytes(path), path)
    if not isinstance(loaded, np.lib.npyio.NpzFile):
        raise MapFormatError(path, "expected an .npz archive, found a single array")
    with loaded as npz:
        try:
            arrays = {k: npz[k] for k in npz.files}
        except (ValueError, OSError, EOFError, zipfile.BadZipFile) as exc:
            raise MapFormatError(path, f"not a valid .npz file: {exc}") from None
    grid = grid_from_arrays(arrays, path)
    if not grid.name:
        grid = grid.replace(name=Path(path).stem)
    return grid


def write_npz(grid: GridMap, path: PathArg) -> None:
    """Write a whole map (occupancy, cost, unknown, resolution, origin, name) as ``.npz``."""
    buf = io.BytesIO()
    arrays: dict[str, Any] = dict(grid_to_arrays(grid))
    np.savez_compressed(buf, **arrays)
    atomic_write({path: buf.getvalue()})
