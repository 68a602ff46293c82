"""The known map's log-odds layer against a reference written here: each scan lowers
every cell its beams cross (once, however many beams cross it) and raises the cells
its returns land in, within the clamp; the binary view is "log-odds above 0"."""

from __future__ import annotations

import math

import numpy as np
import pytest

from navlab.core.errors import InvalidOption
from navlab.core.grid import GridMap
from navlab.perception.known_map import KnownMap
from navlab.robot.scan import Scan

RES = 0.1


def reference_cells(origin, angles, ranges, max_range, h, step=1e-4):
    """Crossed and hit cells of a scan by dense sampling along each beam (x, y cells)."""
    crossed, hits = set(), set()
    ox, oy = origin
    for a, r in zip(angles, ranges, strict=True):
        reach = r if math.isfinite(r) else max_range
        # stay clear of the cell faces: sample strictly inside the clearing span
        for s in np.arange(step, reach - 2 * step, step):
            x, y = ox + s * math.cos(a), oy + s * math.sin(a)
            crossed.add((math.floor(x / RES), h - 1 - math.floor(y / RES)))
        if math.isfinite(r):
            x, y = ox + (r + 1e-6) * math.cos(a), oy + (r + 1e-6) * math.sin(a)
            hits.add((math.floor(x / RES), h - 1 - math.floor(y / RES)))
    return crossed, hits


def test_one_scan_is_a_miss_per_crossed_cell_and_a_hit_per_return_cell():
    h, w = 40, 40
    km = KnownMap(GridMap.from_occupancy(np.zeros((h, w), bool), resolution=RES))
    rng = np.random.default_rng(3)
    origin = (2.02, 1.97)
    angles = np.linspace(-np.pi, np.pi, 180, endpoint=False)
    ranges = rng.uniform(0.3, 1.6, angles.size)
    ranges[::7] = np.inf                      # some beams see nothing within range
    km.integrate(Scan(origin, 0.0, angles, ranges, 1.8))
    crossed, hits = reference_cells(origin, angles, ranges, 1.8, h)
    want = np.zeros((h, w))
    for i, j in crossed:
        want[j, i] = km.miss                   # once, though many beams cross near the robot
    for i, j in hits:
        want[j, i] = km.hit                    # hit and crossed in one scan: a hit
    # cells the dense sampling may miss by a hair at a corner: compare where both agree
    # to be touched, and demand that nothing else changed
    touched = km.logodds != 0
    ref = want != 0
    assert (touched ^ ref).sum() <= 0.01 * ref.sum(), (touched ^ ref).sum()
    both = touched & ref
    np.testing.assert_array_equal(km.logodds[both], want[both])
    np.testing.assert_array_equal(km.observed, km.logodds > 0)


def test_a_person_walking_through_leaves_no_wall_a_standing_box_stays():
    h, w = 10, 40
    km = KnownMap(GridMap.from_occupancy(np.zeros((h, w), bool), resolution=RES))
    o = (0.05, 0.45)
    one = np.zeros(1)
    # a person stands 1 m ahead for one scan, then walks out of the beam
    km.integrate(Scan(o, 0.0, one, np.array([1.0]), 3.0))
    assert km.occupancy[5, 10]
    seen = []
    for _ in range(3):
        km.integrate(Scan(o, 0.0, one, np.array([np.inf]), 3.0))
        seen.append(bool(km.occupancy[5, 10]))
    assert seen == [True, True, False]         # 0.85 - 0.4 k: clear after three misses
    # a box seen for a minute: clamped at 3.5, cleared by nine free scans
    for _ in range(600):
        km.integrate(Scan(o, 0.0, one, np.array([2.0]), 3.0))
    assert km.logodds[5, 20] == pytest.approx(3.5)
    n = 0
    while km.occupancy[5, 20]:
        km.integrate(Scan(o, 0.0, one, np.array([np.inf]), 3.0))
        n += 1
    assert n == math.ceil(3.5 / 0.4 + 1e-12)
    # and free space seen for a minute is an obstacle again after three returns
    for k in range(1, 4):
        km.integrate(Scan(o, 0.0, one, np.array([1.5]), 3.0))
        assert bool(km.occupancy[5, 15]) == (k == 3)
    p = km.probability
    assert p[0, 0] == 0.5 and p[5, 15] > 0.5 > p[5, 12]


def test_seen_free_and_hit_cells():
    km = KnownMap(GridMap.from_occupancy(np.zeros((10, 40), bool), resolution=RES))
    o = (0.05, 0.45)
    scan = Scan(o, 0.0, np.zeros(1), np.array([np.inf]), 3.0)
    km.integrate(scan)
    assert not km.seen_free([(10, 5)])[0]      # once is not enough
    km.integrate(scan)
    assert km.seen_free([(10, 5), (35, 5), (-1, -1), (99, 99)]).tolist() == [
        True, False, False, False]
    hit = km.hit_cells(Scan(o, 0.0, np.array([0.0, 1.0]), np.array([1.0, np.inf]), 3.0))
    assert hit.tolist() == [[10, 5], [-1, -1]]


def test_bad_log_odds_are_refused():
    g = GridMap.from_occupancy(np.zeros((4, 4), bool), resolution=RES)
    with pytest.raises(InvalidOption, match="hit > 0 > miss"):
        KnownMap(g, miss=0.4)
    with pytest.raises(InvalidOption, match="clamp"):
        KnownMap(g, clamp=(0.5, 3.0))
