"""The navigation function kept up to date incrementally as the known map changes.

Checked against building it afresh on the same map (obstacles grown over the whole map
by :class:`~navlab.cspace.CSpace`, then the wavefront): after every change of a random
sequence (boxes put down, cells cleared, near the edge and in the middle) the grown
map is the same cell for cell and the field the same value for value; and the repairs,
not full rebuilds, did the work.
"""

from __future__ import annotations

import numpy as np
import pytest

from navlab.core.grid import GridMap
from navlab.cspace import CSpace
from navlab.local.navfn import NavigationFunction
from navlab.perception.known_map import KnownMap


def _changes(rng, known, k):
    h, w = known.observed.shape
    if k % 3 == 2:       # clear the observed cells round one of them
        rows, cols = np.nonzero(known.observed)
        j, i = rows[k % len(rows)], cols[k % len(cols)]
        known.observed[max(j - 3, 0):j + 4, max(i - 3, 0):i + 4] = False
    else:                # a small box, anywhere (the edge included)
        x0, y0 = int(rng.integers(0, w - 2)), int(rng.integers(0, h - 2))
        dx, dy = int(rng.integers(1, 4)), int(rng.integers(1, 4))
        known.observed[y0:y0 + dy, x0:x0 + dx] = True
    known.version += 1
    known._grid = None


@pytest.mark.parametrize(("seed", "radius"), [(0, 0.2), (1, 0.35), (2, 0.05), (3, 0.0)])
def test_an_updated_field_is_the_field_built_afresh(seed, radius):
    rng = np.random.default_rng(seed)
    occ = rng.random((60, 80)) < 0.04
    occ[30:33, :50] = True
    occ[48:, 68:] = False             # round the goal
    known = KnownMap(GridMap.from_occupancy(occ, resolution=0.1))
    goal = (7.55, 0.55)
    nf = NavigationFunction(goal, radius)
    nf.update(known)
    for k in range(25):
        _changes(rng, known, k)
        field = nf.update(known)
        fresh = NavigationFunction(goal, radius)
        want = fresh.update(known)
        grown = (CSpace(known.grid, radius, edge_is_wall=True).inflated.occupancy
                 if radius > 0 else known.grid.occupancy)
        np.testing.assert_array_equal(nf._inflated, grown)
        np.testing.assert_array_equal(np.isfinite(field), np.isfinite(want))
        fin = np.isfinite(want)
        np.testing.assert_allclose(field[fin], want[fin], rtol=0, atol=1e-12)
    assert nf.rebuilds == 1 and nf.repairs >= 20, (nf.rebuilds, nf.repairs)
    assert nf.wave_repairs >= 15, nf.wave_repairs


def test_changes_over_most_of_the_map_are_grown_in_full():
    known = KnownMap(GridMap.from_occupancy(np.zeros((20, 20), bool), resolution=0.1))
    nf = NavigationFunction((1.05, 1.05), 0.2)
    nf.update(known)
    known.observed[0, 0] = known.observed[19, 19] = True
    known.version += 1
    known._grid = None
    nf.update(known)
    assert nf.rebuilds == 2 and nf.repairs == 0
    np.testing.assert_array_equal(
        nf._inflated, CSpace(known.grid, 0.2, edge_is_wall=True).inflated.occupancy)
