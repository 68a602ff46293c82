"""C-space of a footprint in heading slices: the obstacles grown by the robot's shape turned.

For each of ``K`` headings ``theta_k = 2 pi k / K`` (counter-clockwise as the map is
drawn, :mod:`navlab.geometry.footprint`), slice ``k`` blocks cell ``c`` exactly when
the footprint at pose ``(c, theta_k)`` touches an obstacle square or reaches off the
map: the obstacles dilated by :func:`navlab.geometry.footprint.footprint_kernel`
(an FFT convolution, :func:`scipy.signal.fftconvolve`). A disc gives ``K`` copies of
:func:`navlab.cspace.inflate` by its radius.

The slices are a picture of the C-space and a fast test at cell centres and bin
headings; the planners test continuous poses exactly
(:func:`navlab.geometry.footprint.poses_collide`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.signal import fftconvolve

from navlab.core.errors import InvalidOption
from navlab.core.grid import GridMap
from navlab.geometry.footprint import Footprint, footprint_kernel

__all__ = ["HeadingSlices", "heading_slices"]


@dataclass(frozen=True, eq=False)
class HeadingSlices:
    """The C-space of one footprint on one map, heading by heading.

    Attributes
    ----------
    blocked : ndarray of bool, shape (K, H, W)
        ``blocked[k, y, x]``: the footprint at cell ``(x, y)`` facing ``angles[k]`` touches
        an obstacle.
    angles : ndarray, shape (K,)
        The headings, radians.
    footprint : Footprint
        In cells.
    """

    blocked: NDArray[np.bool_]
    angles: NDArray[np.float64]
    footprint: Footprint

    def slice_of(self, theta: float) -> int:
        """The index of the slice nearest to heading ``theta`` (radians)."""
        k = len(self.angles)
        return round(theta / (2.0 * math.pi) * k) % k

    def free_fraction(self) -> NDArray[np.float64]:
        """Per slice, the fraction of the map where the footprint fits."""
        return np.asarray(1.0 - self.blocked.mean(axis=(1, 2)), dtype=np.float64)


def heading_slices(grid: GridMap, footprint: Footprint, headings: int = 72, *,
                   edge_is_wall: bool = True) -> HeadingSlices:
    """Grow the obstacles by ``footprint`` (in cells) turned to each of ``headings`` angles.

    Parameters
    ----------
    grid : GridMap
        The map.
    footprint : Footprint
        The robot's shape in cells (:meth:`Footprint.scaled` by ``1 / resolution``).
    headings : int
        ``K >= 1``, the number of slices (72: every 5 degrees).
    edge_is_wall : bool
        Count everything off the map as an obstacle (the planners' rule).

    Examples
    --------
    >>> occ = np.zeros((5, 7), bool); occ[2, 6] = True
    >>> cs = heading_slices(GridMap.from_occupancy(occ), Footprint.rect(3.0, 1.0), 4,
    ...                     edge_is_wall=False)
    >>> cs.blocked[0, 2].astype(int), cs.blocked[1, 2].astype(int)   # facing east, north
    (array([0, 0, 0, 0, 1, 1, 1]), array([0, 0, 0, 0, 0, 1, 1]))
    """
    if isinstance(headings, bool) or not isinstance(headings, int | np.integer) or headings < 1:
        raise InvalidOption(f"headings must be an integer >= 1; got {headings!r}")
    occ = grid.occupancy
    h, w = occ.shape
    angles = 2.0 * math.pi * np.arange(headings) / headings
    out = np.zeros((headings, h, w), dtype=bool)
    kernels = [footprint_kernel(footprint, float(a)) for a in angles]
    n = max(k.shape[0] // 2 for k in kernels)
    padded = np.pad(occ.astype(np.float32), n, constant_values=1.0 if edge_is_wall else 0.0)
    for k, ker in enumerate(kernels):
        # out[c] = any(occ[c + d] for d in kernel): a correlation, i.e. a convolution with
        # the kernel turned by 180 degrees
        conv = fftconvolve(padded, ker[::-1, ::-1].astype(np.float32), mode="same")
        out[k] = conv[n:n + h, n:n + w] > 0.5
    out.setflags(write=False)
    angles.setflags(write=False)
    return HeadingSlices(out, angles, footprint)
