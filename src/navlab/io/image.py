"""Plain raster images as maps (``.png``, ``.pgm``, ``.bmp``, ``.jpg``, ...), via Pillow.

Conventions:

* The image is reduced to grayscale luminance as Pillow's mode ``"L"`` does
  (ITU-R 601-2: ``L = 0.299 R + 0.587 G + 0.114 B``); 16-bit grayscale is scaled to
  0..255 first.
* Transparency is composited onto white, so a fully transparent pixel is free whatever
  its colour, and a half-transparent black one has luminance 127.5.
* Luminance ``< 128`` (dark) is an obstacle; ``>= 128`` (light) is free.
* Image row 0 (the top) is array row 0 and cell ``y = 0``; no flipping.
* Images carry no scale: the map's resolution is ``None`` unless given.
* The writer writes a mode ``"L"`` image: black (0) obstacles, white (255) free.
  It writes ``.png``, ``.pgm`` (binary P5) and ``.bmp``, all lossless.

ROS ``map_server`` maps (a ``.yaml`` beside the image) have their own thresholds and
unknown cells: see :mod:`navlab.io.ros`.
"""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike, NDArray
from PIL import Image, UnidentifiedImageError

from navlab.core.errors import MapFormatError
from navlab.core.grid import GridMap
from navlab.io._common import PathArg, atomic_write, read_bytes

__all__ = [
    "IMAGE_READ_SUFFIXES",
    "IMAGE_WRITE_SUFFIXES",
    "encode_image",
    "occupancy_from_luminance",
    "parse_image",
    "read_image",
    "write_image",
]

#: Suffixes :func:`navlab.io.load_map` reads as plain images.
IMAGE_READ_SUFFIXES = (".png", ".pgm", ".ppm", ".bmp", ".gif", ".jpg", ".jpeg", ".tif", ".tiff")
#: Suffixes :func:`write_image` writes, and the Pillow format of each.
IMAGE_WRITE_SUFFIXES = {".png": "PNG", ".pgm": "PPM", ".bmp": "BMP"}

_ALPHA_MODES = ("RGBA", "LA", "PA", "RGBa", "La")


def open_image(data: bytes, path: PathArg) -> Image.Image:
    """Decode image bytes with Pillow; undecodable data is a :class:`MapFormatError`."""
    try:
        im = Image.open(io.BytesIO(data))
        im.load()
    except (UnidentifiedImageError, OSError, ValueError, SyntaxError) as exc:
        raise MapFormatError(path, f"not a readable image: {exc}") from None
    return im


def _wide_to_8bit(im: Image.Image, path: PathArg) -> NDArray[np.float64] | None:
    """Pixels of a 16/32-bit grayscale image scaled to 0..255, or None for other modes."""
    if im.mode == "I" or im.mode.startswith("I;16"):
        return np.clip(np.asarray(im, dtype=np.float64) * (255.0 / 65535.0), 0.0, 255.0)
    if im.mode == "F":
        raise MapFormatError(path, "floating-point images are not supported")
    return None


def _has_alpha(im: Image.Image) -> bool:
    return im.mode in _ALPHA_MODES or "transparency" in im.info


def image_luminance(
    im: Image.Image, path: PathArg = "<image>"
) -> tuple[NDArray[np.float64], NDArray[np.float64] | None]:
    """Luminance (0..255) of a Pillow image and its alpha (0..255), or ``None`` if opaque."""
    wide = _wide_to_8bit(im, path)
    if wide is not None:
        return wide, None
    if _has_alpha(im):
        rgba = im.convert("RGBA")
        lum = np.asarray(rgba.convert("L"), dtype=np.float64)
        return lum, np.asarray(rgba.getchannel("A"), dtype=np.float64)
    return np.asarray(im.convert("L"), dtype=np.float64), None


def image_channel_mean(
    im: Image.Image, path: PathArg = "<image>"
) -> tuple[NDArray[np.float64], NDArray[np.float64] | None]:
    """Mean of the colour channels (0..255), as ``map_server`` computes it, and alpha."""
    wide = _wide_to_8bit(im, path)
    if wide is not None:
        return wide, None
    alpha = None
    if _has_alpha(im):
        rgba = np.asarray(im.convert("RGBA"), dtype=np.float64)
        colour, alpha = rgba[..., :3], rgba[..., 3]
        if im.mode in ("LA", "La") or (im.mode == "L" and "transparency" in im.info):
            return colour[..., 0], alpha
        return colour.mean(axis=-1), alpha
    if im.mode in ("1", "L"):
        return np.asarray(im.convert("L"), dtype=np.float64), None
    return np.asarray(im.convert("RGB"), dtype=np.float64).mean(axis=-1), None


def occupancy_from_luminance(
    luminance: ArrayLike, alpha: ArrayLike | None = None, *, threshold: float = 128.0
) -> NDArray[np.bool_]:
    """Obstacles of a grayscale picture: dark pixels, after compositing alpha onto white.

    Parameters
    ----------
    luminance : array_like, shape (H, W)
        Gray values 0 (black) .. 255 (white).
    alpha : array_like, shape (H, W), optional
        Opacity 0 (transparent) .. 255 (opaque).
    threshold : float, optional
        Values below it are obstacles. Default 128.

    Examples
    --------
    >>> occupancy_from_luminance([[0, 127, 128, 255]]).tolist()
    [[True, True, False, False]]
    >>> occupancy_from_luminance([[0, 0]], alpha=[[255, 0]]).tolist()   # transparent = free
    [[True, False]]

    """
    lum = np.asarray(luminance, dtype=np.float64)
    if alpha is not None:
        a = np.asarray(alpha, dtype=np.float64) / 255.0
        lum = lum * a + 255.0 * (1.0 - a)
    return lum < threshold


def parse_image(
    data: bytes, path: PathArg = "<image>", *, resolution: float | None = None, name: str = ""
) -> GridMap:
    """Decode image bytes into a map: dark (< 128) obstacles, transparent free."""
    im = open_image(data, path)
    lum, alpha = image_luminance(im, path)
    return GridMap(occupancy_from_luminance(lum, alpha), resolution=resolution, name=name)


def read_image(path: PathArg, *, resolution: float | None = None) -> GridMap:
    """Read an image file as a map; the map is named after the file stem.

    Parameters
    ----------
    path : str or PathLike
        Any image Pillow reads (``.png``, ``.pgm``, ``.bmp``, ``.jpg``, ...).
    resolution : float, optional
        Metres per cell (images carry none).

    Examples
    --------
    >>> import tempfile, pathlib
    >>> with tempfile.TemporaryDirectory() as d:
    ...     p = pathlib.Path(d) / "room.png"
    ...     write_image(GridMap.from_occupancy([[1, 0, 0], [1, 1, 0]]), p)
    ...     g = read_image(p, resolution=0.1)
    >>> g.name, g.resolution, g.occupancy.astype(int).tolist()
    ('room', 0.1, [[1, 0, 0], [1, 1, 0]])

    """
    return parse_image(read_bytes(path), path, resolution=resolution, name=Path(path).stem)


def encode_image(grid: GridMap, format: str = "PNG") -> bytes:
    """Encode a map as a mode ``"L"`` image of a map: 0 obstacles, 255 free."""
    pixels = np.where(grid.occupancy, np.uint8(0), np.uint8(255))
    buf = io.BytesIO()
    Image.fromarray(pixels).save(buf, format=format)
    return buf.getvalue()


def write_image(grid: GridMap, path: PathArg) -> None:
    """Write a map as a black-and-white image (atomically); ``.png``, ``.pgm`` or ``.bmp``."""
    suffix = Path(path).suffix.lower()
    fmt = IMAGE_WRITE_SUFFIXES.get(suffix)
    if fmt is None:
        known = ", ".join(IMAGE_WRITE_SUFFIXES)
        raise MapFormatError(path, f"cannot write images as {suffix or 'no suffix'!r}; use {known}")
    atomic_write({path: encode_image(grid, fmt)})
