"""Path metrics against direct computations."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from navlab.core.grid import GridMap
from navlab.cspace import CSpace
from navlab.path import curvature, path_length, path_metrics, turning_angles
from navlab.path.metrics import clearance_profile
from tests.reference import point_clearance, sample, square_clearance

polylines = st.lists(st.tuples(st.integers(0, 9), st.integers(0, 7)), min_size=1, max_size=12)


@given(polylines)
def test_length_turns_and_curvature(pts):
    p = np.array(pts, float)
    assert path_length(p) == pytest.approx(sum(math.dist(a, b) for a, b in itertools.pairwise(pts)))
    q = [pts[0]] + [b for a, b in itertools.pairwise(pts) if a != b]
    ref_turn, ref_k = [], []
    for a, b, c in zip(q, q[1:], q[2:], strict=False):
        h1 = math.atan2(b[1] - a[1], b[0] - a[0])
        h2 = math.atan2(c[1] - b[1], c[0] - b[0])
        ref_turn.append(abs(math.remainder(h2 - h1, 2 * math.pi)))
        la, lb, lc = math.dist(a, b), math.dist(b, c), math.dist(a, c)
        area2 = abs((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]))
        ref_k.append(math.inf if lc == 0 else 2 * area2 / (la * lb * lc))
    np.testing.assert_allclose(turning_angles(p), ref_turn, atol=1e-12)
    np.testing.assert_allclose(curvature(p), ref_k, atol=1e-12)


@given(st.integers(0, 2**32 - 1), polylines, st.booleans())
def test_clearance_profile_covers_the_path(seed, pts, edge):
    occ = np.random.default_rng(seed).random((8, 10)) < 0.2
    grid = GridMap.from_occupancy(occ, resolution=0.1)
    space = CSpace(grid, 0.0, edge_is_wall=edge)
    cells, lengths, _ = clearance_profile(pts, space.clearance_cells)
    assert lengths.sum() == pytest.approx(path_length(pts))
    ref = square_clearance(occ, edge)
    # every sample point lies in (or on the edge of) one of the listed cells
    listed = {tuple(c) for c in cells.tolist()}
    for q in sample(pts, 0.05):
        assert tuple(np.floor(q + 0.5).astype(int).tolist()) in listed
    m = path_metrics(pts, space)
    assert m.min_clearance_m == pytest.approx(min(ref[y, x] for x, y in listed) * 0.1)
    # the true distance of the polyline's points is never below the reported minimum
    # minus half a cell's diagonal (the reported value is per cell)
    true = point_clearance(sample(pts, 0.01), occ, edge)
    assert true.min() >= m.min_clearance_m / 0.1 - math.sqrt(0.5) - 1e-9
