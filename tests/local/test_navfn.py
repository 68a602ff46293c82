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


def _reference(field, frame, pts):
    """Bilinear values and descent, written with whole-array numpy (the old code)."""
    c = frame.to_cell(np.asarray(pts, dtype=np.float64))
    h, w = field.shape
    i0, j0 = np.floor(c[:, 0]).astype(int), np.floor(c[:, 1]).astype(int)
    fx, fy = c[:, 0] - i0, c[:, 1] - j0
    vals = np.full((len(c), 4), np.inf)
    for k, (di, dj) in enumerate(((0, 0), (1, 0), (0, 1), (1, 1))):
        ii, jj = i0 + di, j0 + dj
        ok = (ii >= 0) & (jj >= 0) & (ii < w) & (jj < h)
        vals[ok, k] = field[jj[ok], ii[ok]]
    wts = np.stack([(1 - fx) * (1 - fy), fx * (1 - fy), (1 - fx) * fy, fx * fy], axis=1)
    fin = np.isfinite(vals)
    wsum = np.where(fin, wts, 0.0).sum(axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        v = np.where(fin, vals * wts, 0.0).sum(axis=1) / wsum
    none = ~fin.any(axis=1)
    v[none] = np.inf
    edge = (wsum <= 0) & ~none
    v[edge] = np.where(fin, vals, np.inf).min(axis=1)[edge]
    top = np.where(none, 0.0, np.where(fin, vals, -np.inf).max(axis=1))[:, None]
    filled = np.where(fin, vals, top + 2.0 * frame.res)
    v00, v10, v01, v11 = filled.T
    gx = (1 - fy) * (v10 - v00) + fy * (v11 - v01)
    gy = (1 - fx) * (v01 - v00) + fx * (v11 - v10)
    ang = np.arctan2(gy, -gx)
    ang[(np.hypot(gx, gy) < 1e-12) | none] = np.nan
    return v, ang


def test_values_and_descent_are_the_bilinear_interpolant_of_the_field():
    rng = np.random.default_rng(9)
    occ = rng.random((30, 40)) < 0.04
    occ[-6:, -6:] = False
    known = KnownMap(GridMap.from_occupancy(occ, resolution=0.1))
    nf = NavigationFunction((3.75, 0.25), 0.05)
    field = nf.update(known)
    pts = np.column_stack([rng.uniform(-0.2, 4.2, 4000), rng.uniform(-0.2, 3.2, 4000)])
    pts[:50] = np.round(pts[:50], 1)                  # on cell boundaries
    v, a = nf.at(known, pts)
    rv, ra = _reference(field, known.frame, pts)
    np.testing.assert_array_equal(np.isfinite(v), np.isfinite(rv))
    np.testing.assert_allclose(v[np.isfinite(rv)], rv[np.isfinite(rv)], rtol=0, atol=1e-12)
    np.testing.assert_array_equal(np.isnan(a), np.isnan(ra))
    np.testing.assert_allclose(a[~np.isnan(ra)], ra[~np.isnan(ra)], rtol=0, atol=1e-12)
    assert np.isinf(v).any() and np.isnan(a).any() and np.isfinite(v).sum() > 1000
