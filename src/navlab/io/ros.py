"""ROS ``map_server`` maps: a YAML file of metadata beside an image (``.pgm``, ``.png``).

The YAML keys (as in ROS 1 ``map_server`` and ROS 2 ``nav2_map_server``):

=====================  ===========  ============================================
key                    required     meaning
=====================  ===========  ============================================
``image``              yes          image file, relative to the YAML file's folder
``resolution``         yes          metres per cell, > 0
``origin``             yes          ``[x, y, yaw]`` of the lower-left corner
``negate``             no (0)       0: dark = occupied; 1: light = occupied
``occupied_thresh``    no (0.65)    above it a cell is occupied
``free_thresh``        no (0.196)   below it a cell is free
``mode``               no           ``trinary`` (default), ``scale`` or ``raw``
=====================  ===========  ============================================

Semantics, per pixel, with ``v`` the mean of the colour channels (0..255):

* ``trinary`` and ``scale``: ``p = (255 - v) / 255`` (``p = v / 255`` if ``negate``);
  ``p > occupied_thresh`` is occupied, ``p < free_thresh`` free, anything between is
  unknown. A pixel with alpha 0 is unknown. (``map_server``'s ``scale`` mode would give
  the in-between cells graded costs 1..99; a boolean grid keeps them unknown.)
* ``raw``: ``v`` is the occupancy 0..100 itself; ``negate`` and alpha are ignored, as
  in ``nav2_map_server``. ``v >= 100 * occupied_thresh`` is occupied,
  ``v <= 100 * free_thresh`` free, anything else (between, or above 100, such as 255
  for ``-1``) unknown.

Choices that differ from ``map_server`` in corner cases: the mean never includes the
alpha channel (ROS averages alpha in, in ``trinary`` mode only), and ``negate``,
``occupied_thresh`` and ``free_thresh`` may be omitted (defaults above). Numbers
written as strings (``1e-3``, which YAML 1.1 reads as a string) are accepted.

Unknown cells become blocked (``unknown="blocked"``, the default) or free
(``unknown="free"``); the map's ``unknown`` mask records them either way.

Image row 0 is the top of the map (largest world ``y``) and array row 0; the ROS
``origin`` is the lower-left corner, which :class:`~navlab.core.grid.GridMap` uses as
is, so nothing is flipped.

The writer writes ``NAME.pgm`` (binary P5: 0 occupied, 254 free, 205 unknown) and
``NAME.yaml`` (``negate: 0``, ``occupied_thresh: 0.65``, ``free_thresh: 0.196``,
``mode: trinary``). A map without a resolution is written with ``resolution: 1.0``.
A cell in the ``unknown`` mask is written 205 whether it was resolved blocked or free.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from numpy.typing import ArrayLike, NDArray

from navlab.core.errors import MapFormatError
from navlab.core.grid import GridMap
from navlab.io._common import PathArg, atomic_write, check_unknown_policy, read_bytes
from navlab.io.image import image_channel_mean, open_image

__all__ = [
    "ROS_MODES",
    "RosMapMeta",
    "encode_pgm",
    "format_ros_yaml",
    "parse_ros_yaml",
    "read_ros_yaml",
    "ros_classify",
    "ros_grid",
    "write_ros_yaml",
]

ROS_MODES = ("trinary", "scale", "raw")

#: PGM values the writer uses (those of ``map_saver``).
PGM_OCCUPIED, PGM_FREE, PGM_UNKNOWN = 0, 254, 205


@dataclass(frozen=True)
class RosMapMeta:
    r"""The validated contents of a ``map_server`` YAML file.

    Examples
    --------
    >>> m = parse_ros_yaml("image: a.pgm\nresolution: 0.05\norigin: [-1, 2, 0]\n")
    >>> m.image, m.resolution, m.origin, m.mode, m.negate
    ('a.pgm', 0.05, (-1.0, 2.0, 0.0), 'trinary', False)

    """

    image: str
    resolution: float
    origin: tuple[float, float, float]
    negate: bool = False
    occupied_thresh: float = 0.65
    free_thresh: float = 0.196
    mode: str = "trinary"


def _key_lines(text: str) -> dict[str, int]:
    """1-based line of each top-level key (for error messages)."""
    try:
        node = yaml.compose(text, Loader=yaml.SafeLoader)
    except yaml.YAMLError:
        return {}
    if not isinstance(node, yaml.MappingNode):
        return {}
    return {
        str(k.value): k.start_mark.line + 1
        for k, _ in node.value
        if isinstance(k, yaml.ScalarNode)
    }


def _number(value: Any) -> float | None:
    if isinstance(value, bool):
        return None
    if isinstance(value, (int, float)):
        return float(value)
    if isinstance(value, str):
        try:
            return float(value)
        except ValueError:
            return None
    return None


def parse_ros_yaml(text: str, path: PathArg = "<string>") -> RosMapMeta:
    r"""Parse and validate the text of a ``map_server`` YAML file.

    Raises
    ------
    MapFormatError
        For invalid YAML (with the line YAML reports), a missing required key, a value
        of the wrong type, thresholds outside [0, 1] or ``free_thresh >= occupied_thresh``,
        or an unknown ``mode``; the message names the key and its line.

    Examples
    --------
    >>> parse_ros_yaml("image: a.pgm\norigin: [0, 0, 0]\n", "m.yaml")
    Traceback (most recent call last):
    ...
    navlab.core.errors.MapFormatError: m.yaml: missing required key 'resolution'

    """
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        problem = getattr(exc, "problem", None) or str(exc)
        line = mark.line + 1 if mark is not None else None
        raise MapFormatError(path, f"invalid YAML: {problem}", line=line) from None
    if not isinstance(data, dict):
        kind = "empty" if data is None else f"a {type(data).__name__}"
        raise MapFormatError(path, f"expected a mapping of map_server keys, but the file is {kind}")
    lines = _key_lines(text)

    def fail(key: str, message: str) -> MapFormatError:
        return MapFormatError(path, message, line=lines.get(key))

    for key in ("image", "resolution", "origin"):
        if key not in data:
            raise MapFormatError(path, f"missing required key {key!r}")

    image = data["image"]
    if not isinstance(image, str) or not image.strip():
        raise fail("image", f"image: expected a file name, got {image!r}")

    resolution = _number(data["resolution"])
    if resolution is None or not (math.isfinite(resolution) and resolution > 0):
        got = data["resolution"]
        raise fail("resolution", f"resolution: expected a positive number, got {got!r}")

    raw_origin = data["origin"]
    origin = [_number(v) for v in raw_origin] if isinstance(raw_origin, list) else []
    if len(origin) != 3 or any(v is None or not math.isfinite(v) for v in origin):
        raise fail("origin", f"origin: expected [x, y, yaw] (three numbers), got {raw_origin!r}")
    ox, oy, yaw = (float(v) for v in origin if v is not None)

    negate_raw = data.get("negate", 0)
    if isinstance(negate_raw, bool):
        negate = negate_raw
    elif _number(negate_raw) in (0.0, 1.0):
        negate = _number(negate_raw) == 1.0
    else:
        raise fail("negate", f"negate: expected 0 or 1, got {negate_raw!r}")

    thresholds = {}
    for key, default in (("occupied_thresh", 0.65), ("free_thresh", 0.196)):
        raw = data.get(key, default)
        v = _number(raw)
        if v is None or not (0.0 <= v <= 1.0):
            raise fail(key, f"{key}: expected a number between 0 and 1, got {raw!r}")
        thresholds[key] = v
    if thresholds["free_thresh"] >= thresholds["occupied_thresh"]:
        raise fail(
            "free_thresh",
            f"free_thresh ({thresholds['free_thresh']:g}) must be less than "
            f"occupied_thresh ({thresholds['occupied_thresh']:g})",
        )

    mode = data.get("mode", "trinary")
    if not isinstance(mode, str) or mode.lower() not in ROS_MODES:
        raise fail("mode", f"mode: expected one of {', '.join(ROS_MODES)}, got {mode!r}")

    return RosMapMeta(
        image=image,
        resolution=resolution,
        origin=(ox, oy, yaw),
        negate=negate,
        occupied_thresh=thresholds["occupied_thresh"],
        free_thresh=thresholds["free_thresh"],
        mode=mode.lower(),
    )


def ros_classify(
    values: ArrayLike, alpha: ArrayLike | None, meta: RosMapMeta
) -> tuple[NDArray[np.bool_], NDArray[np.bool_]]:
    """Classify pixel values as ``map_server`` does.

    Parameters
    ----------
    values : array_like, shape (H, W)
        Mean of the colour channels, 0..255.
    alpha : array_like, shape (H, W), optional
        Opacity 0..255; alpha 0 is unknown in ``trinary`` and ``scale`` modes.
    meta : RosMapMeta
        Mode, ``negate`` and thresholds.

    Returns
    -------
    occupied, unknown : ndarray of bool
        Disjoint masks; the remaining cells are free.

    Examples
    --------
    >>> meta = RosMapMeta("m.pgm", 0.05, (0.0, 0.0, 0.0))
    >>> occ, unk = ros_classify([[0, 205, 254]], None, meta)
    >>> occ.tolist(), unk.tolist()
    ([[True, False, False]], [[False, True, False]])

    """
    v = np.asarray(values, dtype=np.float64)
    if meta.mode == "raw":
        occupied = (v >= 100.0 * meta.occupied_thresh) & (v <= 100.0)
        free = v <= 100.0 * meta.free_thresh
        return occupied, ~(occupied | free)
    p = v / 255.0 if meta.negate else (255.0 - v) / 255.0
    occupied = p > meta.occupied_thresh
    free = p < meta.free_thresh
    if alpha is not None:
        transparent = np.asarray(alpha) == 0
        occupied &= ~transparent
        free &= ~transparent
    return occupied, ~(occupied | free)


def ros_grid(
    values: ArrayLike,
    alpha: ArrayLike | None,
    meta: RosMapMeta,
    *,
    unknown: str = "blocked",
    name: str = "",
) -> GridMap:
    """Build the map of classified pixels: resolution, origin and the ``unknown`` mask.

    Examples
    --------
    >>> meta = RosMapMeta("m.pgm", 0.5, (1.0, 2.0, 0.0))
    >>> g = ros_grid([[0, 205], [254, 254]], None, meta, unknown="free")
    >>> g.occupancy.tolist(), g.unknown.tolist()
    ([[True, False], [False, False]], [[False, True], [False, False]])
    >>> g.cell_to_world((0, 1)).tolist()          # bottom-left cell centre
    [1.25, 2.25]

    """
    check_unknown_policy(unknown)
    occupied, unk = ros_classify(values, alpha, meta)
    occupancy = occupied | unk if unknown == "blocked" else occupied
    return GridMap(
        occupancy, resolution=meta.resolution, origin=meta.origin, unknown=unk, name=name
    )


def read_ros_yaml(path: PathArg, *, unknown: str = "blocked") -> GridMap:
    """Read a ``map_server`` map (the YAML file; the image is found relative to it).

    Parameters
    ----------
    path : str or PathLike
        The ``.yaml`` file.
    unknown : {"blocked", "free"}, optional
        What unknown cells become. Default ``"blocked"``.

    Returns
    -------
    GridMap
        With ``resolution``, ``origin`` and the ``unknown`` mask; named after the
        YAML file's stem.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> grid = GridMap.from_occupancy([[1, 0], [0, 0]], resolution=0.05,
    ...                               origin=(-1.0, -2.0, 0.0))
    >>> with tempfile.TemporaryDirectory() as d:
    ...     write_ros_yaml(grid, pathlib.Path(d) / "office.yaml")
    ...     print(sorted(p.name for p in pathlib.Path(d).iterdir()))
    ...     g = read_ros_yaml(pathlib.Path(d) / "office.yaml")
    ['office.pgm', 'office.yaml']
    >>> g.name, g.resolution, g.origin, g.occupancy.astype(int).tolist()
    ('office', 0.05, (-1.0, -2.0, 0.0), [[1, 0], [0, 0]])

    """
    check_unknown_policy(unknown)
    raw = read_bytes(path)
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        raise MapFormatError(path, "not a text file (expected map_server YAML)") from None
    meta = parse_ros_yaml(text, path)
    image_path = Path(path).parent / meta.image
    line = _key_lines(text).get("image")
    if not image_path.is_file():
        raise MapFormatError(
            path, f"image file {meta.image!r} not found (looked for {image_path})", line=line
        )
    try:
        data = image_path.read_bytes()
    except OSError as exc:
        raise MapFormatError(
            path, f"cannot read image file {meta.image!r}: {exc.strerror or exc}", line=line
        ) from None
    try:
        im = open_image(data, image_path)
        values, alpha = image_channel_mean(im, image_path)
    except MapFormatError as exc:
        raise MapFormatError(path, f"image {meta.image!r}: {exc.reason}", line=line) from None
    return ros_grid(values, alpha, meta, unknown=unknown, name=Path(path).stem)


def encode_pgm(pixels: ArrayLike) -> bytes:
    r"""Binary (P5) PGM bytes of an 8-bit gray array.

    Examples
    --------
    >>> encode_pgm([[0, 254]])
    b'P5\n2 1\n255\n\x00\xfe'

    """
    a = np.asarray(pixels)
    if a.ndim != 2:
        raise ValueError(f"expected a 2D array, got shape {a.shape}")
    header = f"P5\n{a.shape[1]} {a.shape[0]}\n255\n".encode("ascii")
    return header + np.ascontiguousarray(a, dtype=np.uint8).tobytes()


def ros_pixels(grid: GridMap) -> NDArray[np.uint8]:
    """Draw a map as ``map_saver`` does: 0 occupied, 254 free, 205 unknown."""
    pixels = np.where(grid.occupancy, np.uint8(PGM_OCCUPIED), np.uint8(PGM_FREE))
    if grid.unknown is not None:
        pixels[grid.unknown] = PGM_UNKNOWN
    return pixels


def format_ros_yaml(meta: RosMapMeta) -> str:
    """Format map metadata as YAML (floats written so YAML reads them back exactly).

    Examples
    --------
    >>> print(format_ros_yaml(RosMapMeta("m.pgm", 0.05, (0.0, -1.5, 0.0))), end="")
    image: m.pgm
    mode: trinary
    resolution: 0.05
    origin: [0.0, -1.5, 0.0]
    negate: 0
    occupied_thresh: 0.65
    free_thresh: 0.196

    """
    doc = {
        "image": meta.image,
        "mode": meta.mode,
        "resolution": float(meta.resolution),
        "origin": [float(v) for v in meta.origin],
        "negate": int(meta.negate),
        "occupied_thresh": float(meta.occupied_thresh),
        "free_thresh": float(meta.free_thresh),
    }
    return yaml.safe_dump(doc, sort_keys=False, default_flow_style=None)


def write_ros_yaml(grid: GridMap, path: PathArg) -> None:
    """Write a map as ``NAME.yaml`` plus ``NAME.pgm`` beside it (both atomically).

    The map's resolution is used, or 1.0 if it has none; see the module docstring for
    the pixel values.
    """
    yaml_path = Path(path)
    pgm_path = yaml_path.with_suffix(".pgm")
    if pgm_path == yaml_path:
        raise MapFormatError(path, "the map_server YAML file must not end in .pgm")
    meta = RosMapMeta(
        image=pgm_path.name,
        resolution=grid.resolution if grid.resolution is not None else 1.0,
        origin=grid.origin,
    )
    atomic_write(
        {
            pgm_path: encode_pgm(ros_pixels(grid)),
            yaml_path: format_ros_yaml(meta).encode("utf-8"),
        }
    )
