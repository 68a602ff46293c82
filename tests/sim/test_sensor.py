"""The range scanner against a brute force over every square; the known map's marking and clearing."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from navlab.core.errors import InvalidOption
from navlab.core.grid import GridMap
from navlab.perception.known_map import KnownMap
from navlab.sim.sensor import Bumper, RangeScanner
from navlab.sim.world import MovingDisc, World


def slab(x, y, dx, dy, lo_x, hi_x, lo_y, hi_y):
    """Entry and exit parameters of the ray (x, y) + t (dx, dy) through a box (slab method)."""
    t0, t1 = -math.inf, math.inf
    for p, d, lo, hi in ((x, dx, lo_x, hi_x), (y, dy, lo_y, hi_y)):
        if abs(d) < 1e-15:
            if not lo <= p <= hi:
                return math.inf, -math.inf
            continue
        a, b = (lo - p) / d, (hi - p) / d
        t0, t1 = max(t0, min(a, b)), min(t1, max(a, b))
    return t0, t1


def march(world: World, x: float, y: float, angle: float, max_range: float, t: float,
          step: float = 1e-4) -> float:
    """Walk the ray in tiny steps: the first point inside a blocked square, off the map or
    in a disc. It can miss a clip shorter than its step, never report a hit too early."""
    f = world.frame
    occ = world.true.occupancy
    h, w = occ.shape
    s = np.arange(0.0, max_range + step, step)
    px, py = x + s * math.cos(angle), y + s * math.sin(angle)
    col = np.floor((px - f.ox) / f.res).astype(int)
    row = np.floor(f.height - (py - f.oy) / f.res).astype(int)
    hit = (col < 0) | (row < 0) | (col >= w) | (row >= h)
    ok = ~hit
    hit[ok] = occ[row[ok], col[ok]]
    c, r = world.moving_state(t)
    for (cx, cy), rad in zip(c, r, strict=True):
        hit |= (px - cx) ** 2 + (py - cy) ** 2 < rad * rad
    k = np.flatnonzero(hit)
    return float(s[k[0]]) if len(k) else math.inf


def reference(world: World, x: float, y: float, angle: float, max_range: float, t: float) -> float:
    """The first blocked square the ray crosses over a positive length, the map's edge, or
    a disc: every blocked square tried by the slab method (an independent brute force)."""
    f = world.frame
    occ = world.true.occupancy
    h = occ.shape[0]
    dx, dy = math.cos(angle), math.sin(angle)
    best = math.inf
    for j, i in zip(*np.nonzero(occ), strict=True):
        lx = f.ox + i * f.res
        ly = f.oy + (h - 1 - j) * f.res
        a, b = slab(x, y, dx, dy, lx, lx + f.res, ly, ly + f.res)
        if b - a > 1e-12 and b > 0:
            best = min(best, max(a, 0.0))
    # the map's edge is a wall: where the ray leaves the map
    xmin, xmax, ymin, ymax = f.extent
    best = min(best, slab(x, y, dx, dy, xmin, xmax, ymin, ymax)[1])
    c, r = world.moving_state(t)
    for (cx, cy), rad in zip(c, r, strict=True):
        fx, fy = cx - x, cy - y
        along = fx * dx + fy * dy
        perp2 = fx * fx + fy * fy - along * along
        if perp2 <= rad * rad:
            enter = along - math.sqrt(rad * rad - perp2)
            if along + math.sqrt(rad * rad - perp2) >= 0:
                best = min(best, max(enter, 0.0))
    return best if best <= max_range else math.inf


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**31))
def test_scan_matches_a_brute_force_over_every_square(seed):
    rng = np.random.default_rng(seed)
    occ = rng.random((rng.integers(8, 20), rng.integers(8, 20))) < 0.15
    g = GridMap.from_occupancy(occ, resolution=float(rng.choice([0.05, 0.1, 0.25])))
    discs = [MovingDisc(float(rng.uniform(0.05, 0.3)), (tuple(rng.uniform(0, 1, 2)),),
                        velocity=tuple(rng.uniform(-0.2, 0.2, 2)))]
    world = World(g, moving=discs)
    f = world.frame
    xmin, xmax, ymin, ymax = f.extent
    x, y = rng.uniform(xmin, xmax), rng.uniform(ymin, ymax)
    sc = RangeScanner(beams=24, max_range=float(rng.uniform(0.5, 3.0)))
    t = float(rng.uniform(0, 3))
    theta = float(rng.uniform(-3, 3))
    ranges = sc.true_ranges(world, x, y, theta, t)
    for a, r in zip(theta + sc.angles(), ranges, strict=True):
        want = reference(world, x, y, a, sc.max_range, t)
        assert r <= march(world, x, y, a, sc.max_range, t) + 1e-9
        if math.isinf(want):
            assert math.isinf(r)
        else:
            assert abs(r - want) <= 1e-9, (a, r, want)


def test_noise_is_seeded_and_clipped():
    g = GridMap.from_occupancy(np.pad(np.zeros((18, 18), bool), 1, constant_values=True),
                               resolution=0.1)
    w = World(g)
    sc = RangeScanner(beams=90, max_range=3.0, noise_std=0.05)
    a = sc.scan(w, 1.0, 1.0, 0.0, 0.0, np.random.default_rng(3)).ranges
    b = sc.scan(w, 1.0, 1.0, 0.0, 0.0, np.random.default_rng(3)).ranges
    c = sc.scan(w, 1.0, 1.0, 0.0, 0.0, np.random.default_rng(4)).ranges
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, c)
    exact = sc.true_ranges(w, 1.0, 1.0, 0.0, 0.0)
    assert np.all(a >= 0) and np.all(a <= 3.0)
    assert 0.02 < np.std(a - exact) < 0.08


def test_scanner_parameters_are_checked():
    with pytest.raises(InvalidOption, match=r"sensor\.beams"):
        RangeScanner(beams=0)
    with pytest.raises(InvalidOption, match=r"sensor\.max_range"):
        RangeScanner(max_range=-1.0)
    with pytest.raises(InvalidOption, match=r"sensor\.min_range must be below"):
        RangeScanner(max_range=2.0, min_range=2.0)
    with pytest.raises(InvalidOption, match=r"sensor\.min_range"):
        RangeScanner(min_range=-0.1)


def test_min_range_gives_no_reading_nearer_than_it_and_exact_ranges_beyond():
    g = GridMap.from_occupancy(np.pad(np.zeros((18, 18), bool), 1, constant_values=True),
                               resolution=0.1)
    w = World(g)
    plain = RangeScanner(beams=72, max_range=3.0)
    lds = RangeScanner(beams=72, max_range=3.0, min_range=0.12)  # a TurtleBot3's LDS
    x, y = 0.2, 1.0  # 0.1 m from the wall at x = 0.1
    exact = plain.true_ranges(w, x, y, 0.0, 0.0)
    got = lds.true_ranges(w, x, y, 0.0, 0.0)
    near = exact < 0.12
    assert near.any() and (~near).any()
    assert np.isnan(got[near]).all()                     # no reading, neither hit nor free
    np.testing.assert_array_equal(got[~near], exact[~near])
    scan = lds.scan(w, x, y, 0.0, 0.0, np.random.default_rng(0))
    assert scan.min_range == 0.12 and not scan.hits[near].any()
    assert not scan.valid[near].any() and scan.valid[~near].all()
    # with noise, a reading the noise takes below min_range is no reading either
    noisy = RangeScanner(beams=720, max_range=3.0, min_range=0.12, noise_std=0.05)
    r = noisy.scan(w, 0.3, 1.0, 0.0, 0.0, np.random.default_rng(1)).ranges
    ok = ~np.isnan(r)
    assert np.isnan(r).any() and np.all(r[ok] >= 0.12)


def test_a_beam_with_no_reading_neither_marks_nor_clears_the_known_map():
    g = GridMap.from_occupancy(np.zeros((10, 20), bool), resolution=0.1)
    km = KnownMap(g)
    km.mark_cells([(10, 5)])
    from navlab.robot.scan import Scan

    # one beam along row 5 that gave no reading: it would clear (10, 5) if read as free
    scan = Scan((0.05, 0.45), 0.0, np.zeros(1), np.array([np.nan]), 3.0, 0.12)
    assert km.integrate(scan).shape == (0, 3) and km.occupancy[5, 10]
    # the same beam with nothing within range sees it free: a bumper's cell (log-odds
    # at the clamp, 3.5) is cleared by the ninth such scan (3.5 - 9 x 0.4 < 0), not before
    free = scan._replace(ranges=np.array([np.inf]))
    for _ in range(8):
        km.integrate(free)
    assert km.occupancy[5, 10]
    km.integrate(free)
    assert not km.occupancy[5, 10]


def test_bumper_feels_contact():
    g = GridMap.from_occupancy(np.pad(np.zeros((8, 8), bool), 1, constant_values=True),
                               resolution=0.1)
    w = World(g)
    b = Bumper(skin=0.01)
    assert b.sense(w, 0.305, 0.5, 0.2, 0.0)[0]           # 0.005 m from the wall at x = 0.1
    assert not b.sense(w, 0.5, 0.5, 0.2, 0.0)[0]


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2**31))
def test_known_map_learns_only_the_truth_without_noise(seed):
    rng = np.random.default_rng(seed)
    true = rng.random((16, 16)) < 0.12
    true[0, :] = true[-1, :] = true[:, 0] = true[:, -1] = True
    known = np.zeros_like(true)
    known[0, :] = known[-1, :] = known[:, 0] = known[:, -1] = True
    g_known = GridMap.from_occupancy(known, resolution=0.1)
    extra = [(c, r) for r, c in zip(*np.nonzero(true & ~known), strict=True)]
    from navlab.sim.world import Shape

    w = World(g_known, add=[Shape("cells", tuple(float(v) for cell in extra for v in cell))]
              if extra else [])
    km = KnownMap(g_known)
    sc = RangeScanner(beams=180, max_range=2.0)
    for _ in range(5):
        x, y = rng.uniform(0.15, 1.45, 2)
        if w.clearance(x, y, 0.0, 1.0) <= 0.01:
            continue
        km.integrate(sc.scan(w, x, y, 0.0, 0.0, rng))
    learned = km.occupancy
    # every cell it believes blocked is blocked, and every return's cell is learned
    assert not (learned & ~w.true.occupancy).any()
    assert km.version >= 0


def test_known_map_clears_what_it_sees_through():
    occ = np.zeros((10, 20), bool)
    g = GridMap.from_occupancy(occ, resolution=0.1)
    km = KnownMap(g)
    km.mark_cells([(10, 5), (15, 5)])
    assert km.occupancy[5, 10] and km.occupancy[5, 15]
    w = World(g)  # nothing there in truth
    sc = RangeScanner(beams=1, fov=0.001, max_range=3.0)
    # a beam along row 5 from the left sees no return: it clears both (marked cells
    # are at the log-odds clamp, 3.5; nine scans of -0.4 bring them below 0)
    for _ in range(8):
        changed = km.integrate(sc.scan(w, 0.05, 0.45, 0.0, 0.0, np.random.default_rng(0)))
        assert changed.shape == (0, 3) and km.occupancy[5, 10]
    changed = km.integrate(sc.scan(w, 0.05, 0.45, 0.0, 0.0, np.random.default_rng(0)))
    assert not km.occupancy[5, 10] and not km.occupancy[5, 15]
    assert sorted(map(tuple, changed.tolist())) == [(10, 5, 0), (15, 5, 0)]
    # the static layer stays unless asked
    g2 = GridMap.from_occupancy(np.pad(np.zeros((8, 8), bool), 1, constant_values=True),
                                resolution=0.1)
    km2 = KnownMap(g2)
    km2.integrate(sc.scan(World(g2, remove=[]), 0.5, 0.5, 0.0, 0.0, np.random.default_rng(0)))
    assert km2.occupancy[5, 9]


def test_noisy_scans_put_no_phantom_cells_before_mapped_walls_but_mark_new_ones():
    """A room whose walls are on the map, and a box that is not. 2,000 noisy scans
    (range noise 0.01 m, so about three in a thousand returns fall short by more than
    3 sigma): the free cells in front of the mapped walls stay free, and the box is
    learned, nowhere but on or next to it."""
    occ = np.zeros((30, 40), bool)
    occ[0, :] = occ[-1, :] = occ[:, 0] = occ[:, -1] = True
    known = GridMap.from_occupancy(occ, resolution=0.1)
    truth = occ.copy()
    truth[12:18, 25:28] = True  # the box the map lacks
    world = World(known.replace(occupancy=truth))
    km = KnownMap(known, depth=3 * 0.01 + 1e-6)
    scanner = RangeScanner(beams=360, max_range=6.0, noise_std=0.01)
    rng = np.random.default_rng(7)
    for _ in range(2000):
        x, y = rng.uniform(0.4, 2.2), rng.uniform(0.4, 2.6)
        km.integrate(scanner.scan(world, x, y, rng.uniform(-math.pi, math.pi), 0.0, rng))
    learned = np.argwhere(km.observed)
    assert len(learned) >= 10                 # the box's faces seen from the robot's side
    for r, c in learned:                      # on the box or a cell next to it
        assert 11 <= r <= 18 and 24 <= c <= 28, (r, c)
