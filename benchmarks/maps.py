"""Seeded benchmark maps and far-apart connected queries (no navlab code involved)."""

from __future__ import annotations

import numpy as np
import scipy.ndimage


def random_map(side: int, density: float, seed: int) -> np.ndarray:
    """Uniform random obstacles (True = blocked)."""
    return np.random.default_rng(seed).random((side, side)) < density


def rooms_map(side: int, room: int = 32, door: int = 4, seed: int = 0) -> np.ndarray:
    """A grid of square rooms with one-cell walls and a door in each wall."""
    rng = np.random.default_rng(seed)
    occ = np.zeros((side, side), dtype=bool)
    occ[::room, :] = True
    occ[:, ::room] = True
    for r0 in range(0, side, room):
        for c0 in range(0, side, room):
            # a door in the wall to the right and the wall below each room
            if c0 + room < side:
                d = rng.integers(1, room - door)
                occ[r0 + d : r0 + d + door, c0 + room] = False
            if r0 + room < side:
                d = rng.integers(1, room - door)
                occ[r0 + room, c0 + d : c0 + d + door] = False
    occ[0, :] = occ[:, 0] = False  # no wall along the top and left edges
    return occ


def maze_map(side: int, corridor: int = 4, seed: int = 0) -> np.ndarray:
    """A perfect maze (randomised depth-first carving) with corridors `corridor` wide."""
    rng = np.random.default_rng(seed)
    cells = side // (corridor + 1)
    occ = np.ones((side, side), dtype=bool)
    seen = np.zeros((cells, cells), dtype=bool)
    stack = [(0, 0)]
    seen[0, 0] = True

    def carve(r: int, c: int) -> None:
        y, x = r * (corridor + 1), c * (corridor + 1)
        occ[y : y + corridor, x : x + corridor] = False

    carve(0, 0)
    while stack:
        r, c = stack[-1]
        nbrs = [(r + dr, c + dc) for dr, dc in ((0, 1), (1, 0), (0, -1), (-1, 0))
                if 0 <= r + dr < cells and 0 <= c + dc < cells and not seen[r + dr, c + dc]]
        if not nbrs:
            stack.pop()
            continue
        nr, nc = nbrs[rng.integers(len(nbrs))]
        seen[nr, nc] = True
        carve(nr, nc)
        y0, x0 = min(r, nr) * (corridor + 1), min(c, nc) * (corridor + 1)
        if nr != r:
            occ[y0 + corridor, x0 : x0 + corridor] = False
        else:
            occ[y0 : y0 + corridor, x0 + corridor] = False
        stack.append((nr, nc))
    return occ


def far_queries(occ: np.ndarray, count: int, seed: int, min_frac: float = 0.5):
    """`count` start/goal cell pairs ((x, y), (x, y)) in the largest region, far apart.

    Without corner cutting, 8-connected reachability equals 4-connected reachability,
    so regions are 4-connected components.
    """
    labels, n = scipy.ndimage.label(~occ)
    if n == 0:
        raise ValueError("map has no free cell")
    sizes = np.bincount(labels.ravel())
    sizes[0] = 0
    ys, xs = np.nonzero(labels == sizes.argmax())
    rng = np.random.default_rng(seed)
    h, w = occ.shape
    need = min_frac * max(h, w)
    out = []
    for _ in range(200 * count):
        i, j = rng.integers(len(xs), size=2)
        if max(abs(int(xs[i]) - int(xs[j])), abs(int(ys[i]) - int(ys[j]))) >= need:
            out.append(((int(xs[i]), int(ys[i])), (int(xs[j]), int(ys[j]))))
            if len(out) == count:
                return out
    raise ValueError(f"could not find {count} far-apart queries")
