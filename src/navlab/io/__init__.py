"""Map and scenario files: read and write :class:`~navlab.core.grid.GridMap` by suffix.

=====================  =================================  ===============================
suffix                 format                             module
=====================  =================================  ===============================
``.map``               MovingAI / GPPC grid map           :mod:`navlab.io.movingai`
``.yaml`` ``.yml``     ROS ``map_server`` YAML + image    :mod:`navlab.io.ros`
``.png`` ``.pgm`` ...  plain image, dark = obstacle       :mod:`navlab.io.image`
``.txt`` ``.ascii``    ASCII art (``#`` / ``.``, S, G)    :mod:`navlab.io.ascii`
``.npy``               2D occupancy array                 :mod:`navlab.io.npfile`
``.npz``               the whole GridMap                  :mod:`navlab.io.npfile`
``.scen``              MovingAI scenarios                 :mod:`navlab.io.scenarios`
=====================  =================================  ===============================

Conventions shared by every format:

* Cells are ``(x, y) = (column, row)``, 0-based from the top-left; the first row of
  every file (and the top row of every image) is array row 0. World coordinates
  follow ROS (``y`` up, ``origin`` = lower-left corner), handled by ``GridMap``.
* Every read failure is a :class:`~navlab.core.errors.MapFormatError` naming the file
  and, where there is one, the 1-based line (columns in messages are 1-based too);
  a missing file says ``no such file``. No bare ``OSError`` escapes.
* Every write is atomic: the data is encoded first, written to a temporary file in the
  target's directory, synced, then moved over the target with ``os.replace``. A
  failed write leaves the old file (if any) and no partial file.
* A map read from a file is named after the file stem (``.npz`` keeps its stored name).

Each format also has its own pure functions over text, bytes or arrays (``parse_*``,
``format_*``) with thin ``read_*`` / ``write_*`` wrappers around them.
"""

from __future__ import annotations

import math
from pathlib import Path

from navlab.core.errors import InvalidOption, MapFormatError
from navlab.core.grid import GridMap
from navlab.io._common import PathArg, check_unknown_policy
from navlab.io.ascii import (
    AsciiMap,
    format_ascii,
    parse_ascii,
    parse_ascii_with_markers,
    read_ascii,
    read_ascii_markers,
    write_ascii,
)
from navlab.io.image import (
    IMAGE_READ_SUFFIXES,
    IMAGE_WRITE_SUFFIXES,
    encode_image,
    occupancy_from_luminance,
    parse_image,
    read_image,
    write_image,
)
from navlab.io.movingai import format_movingai, parse_movingai, read_movingai, write_movingai
from navlab.io.npfile import (
    grid_from_arrays,
    grid_to_arrays,
    occupancy_from_array,
    read_npy,
    read_npz,
    write_npy,
    write_npz,
)
from navlab.io.ros import (
    RosMapMeta,
    encode_pgm,
    format_ros_yaml,
    parse_ros_yaml,
    read_ros_yaml,
    ros_classify,
    ros_grid,
    write_ros_yaml,
)
from navlab.io.scenarios import (
    Scenario,
    format_scenarios,
    parse_scenarios,
    read_scenarios,
    scenario_map_path,
    write_scenarios,
)

__all__ = [
    "READ_SUFFIXES",
    "WRITE_SUFFIXES",
    "AsciiMap",
    "RosMapMeta",
    "Scenario",
    "encode_image",
    "encode_pgm",
    "format_ascii",
    "format_movingai",
    "format_ros_yaml",
    "format_scenarios",
    "grid_from_arrays",
    "grid_to_arrays",
    "load_map",
    "occupancy_from_array",
    "occupancy_from_luminance",
    "parse_ascii",
    "parse_ascii_with_markers",
    "parse_image",
    "parse_movingai",
    "parse_ros_yaml",
    "parse_scenarios",
    "read_ascii",
    "read_ascii_markers",
    "read_image",
    "read_movingai",
    "read_npy",
    "read_npz",
    "read_ros_yaml",
    "read_scenarios",
    "ros_classify",
    "ros_grid",
    "save_map",
    "scenario_map_path",
    "write_ascii",
    "write_image",
    "write_movingai",
    "write_npy",
    "write_npz",
    "write_ros_yaml",
    "write_scenarios",
]

#: Suffixes :func:`load_map` reads.
READ_SUFFIXES = (".map", ".yaml", ".yml", *IMAGE_READ_SUFFIXES, ".txt", ".ascii", ".npy", ".npz")
#: Suffixes :func:`save_map` writes.
WRITE_SUFFIXES = (".map", ".yaml", ".yml", *IMAGE_WRITE_SUFFIXES, ".txt", ".ascii", ".npy", ".npz")


def _suffix_error(path: PathArg, suffix: str, known: tuple[str, ...], verb: str) -> MapFormatError:
    what = f"unknown map suffix {suffix!r}" if suffix else "no file suffix"
    hint = "; .scen files are scenarios: use read_scenarios" if suffix == ".scen" else ""
    message = f"{what}: cannot {verb} it; known suffixes: {' '.join(known)}{hint}"
    return MapFormatError(path, message)


def load_map(
    path: PathArg, *, unknown: str = "blocked", resolution: float | None = None
) -> GridMap:
    r"""Read a map file, the format chosen by its suffix (see the module docstring).

    Parameters
    ----------
    path : str or PathLike
        The map file. For a ROS map, the ``.yaml`` file.
    unknown : {"blocked", "free"}, optional
        What the unknown cells of a ROS map become. Default ``"blocked"``.
    resolution : float, optional
        Metres per cell: sets it for formats without one, overrides the file's otherwise.

    Returns
    -------
    GridMap
        Named after the file stem.

    Raises
    ------
    MapFormatError
        For an unknown suffix, a missing or unreadable file, or a malformed one.
    InvalidOption
        For a bad ``unknown`` or ``resolution`` value.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> with tempfile.TemporaryDirectory() as d:
    ...     p = pathlib.Path(d) / "corridor.txt"
    ...     _ = p.write_text("..#\n...\n")
    ...     g = load_map(p, resolution=0.25)
    >>> g
    GridMap(3x2, 1 blocked, name='corridor', resolution=0.25)
    >>> load_map("plan.docx")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    navlab.core.errors.MapFormatError: plan.docx: unknown map suffix '.docx': cannot read it; ...

    """
    check_unknown_policy(unknown)
    if resolution is not None:
        if isinstance(resolution, bool) or not isinstance(resolution, (int, float)):
            raise InvalidOption(f"resolution must be a positive number, got {resolution!r}")
        if not (math.isfinite(resolution) and resolution > 0):
            raise InvalidOption(f"resolution must be a positive number, got {resolution!r}")
    suffix = Path(path).suffix.lower()
    if suffix == ".map":
        grid = read_movingai(path)
    elif suffix in (".yaml", ".yml"):
        grid = read_ros_yaml(path, unknown=unknown)
    elif suffix in IMAGE_READ_SUFFIXES:
        grid = read_image(path)
    elif suffix in (".txt", ".ascii"):
        grid = read_ascii(path)
    elif suffix == ".npy":
        grid = read_npy(path)
    elif suffix == ".npz":
        grid = read_npz(path)
    else:
        raise _suffix_error(path, suffix, READ_SUFFIXES, "read")
    if resolution is not None:
        grid = grid.replace(resolution=float(resolution))
    return grid


def save_map(grid: GridMap, path: PathArg) -> None:
    """Write a map, the format chosen by the suffix; the write is atomic.

    ``.yaml`` / ``.yml`` also writes the ``.pgm`` image beside it. Formats keep what
    they can: ``.map``, ``.txt``, images and ``.npy`` keep the occupancy only; ``.yaml``
    adds resolution (1.0 if none), origin and unknown cells; ``.npz`` keeps everything.

    Raises
    ------
    MapFormatError
        For an unknown suffix, or when the file cannot be written (missing directory,
        no permission); nothing is left half-written.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> grid = GridMap.from_occupancy([[0, 1], [0, 0]])
    >>> with tempfile.TemporaryDirectory() as d:
    ...     save_map(grid, pathlib.Path(d) / "tiny.map")
    ...     print(load_map(pathlib.Path(d) / "tiny.map"))
    GridMap(2x2, 1 blocked, name='tiny')

    """
    if not isinstance(grid, GridMap):
        raise TypeError(f"save_map expects a GridMap, got {type(grid).__name__}")
    suffix = Path(path).suffix.lower()
    if suffix == ".map":
        write_movingai(grid, path)
    elif suffix in (".yaml", ".yml"):
        write_ros_yaml(grid, path)
    elif suffix in IMAGE_WRITE_SUFFIXES:
        write_image(grid, path)
    elif suffix in (".txt", ".ascii"):
        write_ascii(grid, path)
    elif suffix == ".npy":
        write_npy(grid, path)
    elif suffix == ".npz":
        write_npz(grid, path)
    else:
        raise _suffix_error(path, suffix, WRITE_SUFFIXES, "write")
