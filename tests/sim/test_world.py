"""The world: rasterised shapes, moving discs on their schedules, exact contacts."""

from __future__ import annotations

import math

import numpy as np
import pytest

from navlab.core.errors import InvalidOption
from navlab.core.grid import GridMap
from navlab.geometry.frame import Frame
from navlab.geometry.sweep import arc_point
from navlab.sim.world import MovingDisc, Shape, World, rasterize


def grid(h=20, w=30, res=0.1):
    return GridMap.from_occupancy(np.zeros((h, w), bool), resolution=res, origin=(-1.0, 2.0, 0.0))


def brute_raster(shape, g, n=24):
    """A cell is hit when some point strictly inside its square lies strictly inside the shape."""
    f = Frame(g)
    out = np.zeros(g.shape, bool)
    u = (np.arange(n) + 0.5) / n
    for j in range(g.height):
        for i in range(g.width):
            x0 = f.ox + i * f.res
            y0 = f.oy + (g.height - 1 - j) * f.res
            xs, ys = np.meshgrid(x0 + u * f.res, y0 + u * f.res)
            if shape.kind == "box":
                a, b, c, d = shape.bounds()
                inside = (xs > a) & (xs < c) & (ys > b) & (ys < d)
            else:
                cx, cy, r = shape.data
                inside = (xs - cx) ** 2 + (ys - cy) ** 2 < r * r
            out[j, i] = inside.any()
    return out


@pytest.mark.parametrize("shape", [
    Shape("box", (-0.83, 2.31, 0.44, 3.02)),
    Shape("box", (0.5, 3.5, -0.5, 2.5)),
    Shape("disc", (0.1, 3.0, 0.37)),
    Shape("disc", (-0.95, 2.05, 0.2)),
])
def test_rasterize_matches_point_sampling(shape):
    g = grid()
    np.testing.assert_array_equal(rasterize(shape, g), brute_raster(shape, g))


def test_cells_outside_the_map_are_an_error():
    with pytest.raises(InvalidOption, match="outside"):
        rasterize(Shape("cells", (3.0, 40.0)), grid())


@pytest.mark.parametrize("mode", ["loop", "bounce", "stop"])
def test_moving_disc_pieces_reproduce_its_positions(mode):
    m = MovingDisc(0.2, ((0, 0), (2, 0), (2, 1)), speed=0.7, mode=mode, start_time=0.5)
    total = 3.0 + (math.sqrt(5) if mode == "loop" else 0.0)
    for t0 in np.linspace(0, 14, 23):
        pieces = m.pieces(t0, t0 + 0.8)
        assert abs(pieces[0][0] - t0) < 1e-12 and abs(pieces[-1][1] - (t0 + 0.8)) < 1e-9
        for ta, tb, qx, qy, ux, uy in pieces:
            for t in np.linspace(ta, tb, 5):
                p = np.array([qx + (t - ta) * ux, qy + (t - ta) * uy])
                np.testing.assert_allclose(p, m.position(t), atol=1e-9)
            assert math.hypot(ux, uy) <= 0.7 + 1e-12
    # distance along the route grows at the speed (until it stops)
    s = m._arc(0.5 + 2.0)[0]
    assert abs(s - 1.4) < 1e-12
    if mode == "stop":
        np.testing.assert_allclose(m.position(100.0), [2, 1])
    if mode == "loop":
        np.testing.assert_allclose(m.position(0.5 + total / 0.7), [0, 0], atol=1e-9)
    if mode == "bounce":
        np.testing.assert_allclose(m.position(0.5 + 2 * 3.0 / 0.7), [0, 0], atol=1e-9)


def test_constant_velocity_disc():
    m = MovingDisc(0.3, ((1.0, 2.0),), velocity=(0.5, -0.25), start_time=1.0)
    np.testing.assert_allclose(m.position(0.5), [1.0, 2.0])
    np.testing.assert_allclose(m.position(3.0), [2.0, 1.5])
    assert m.max_speed == pytest.approx(math.hypot(0.5, 0.25))


def test_world_contacts_against_sampling():
    rng = np.random.default_rng(5)
    occ = rng.random((20, 30)) < 0.08
    known = GridMap.from_occupancy(occ, resolution=0.1)
    w = World(known, moving=[MovingDisc(0.25, ((1.0, 1.0), (2.5, 1.0)), speed=0.5, mode="bounce")])
    r = 0.12
    checked = 0
    for _ in range(300):
        x, y = rng.uniform(0.2, 2.8), rng.uniform(0.2, 1.8)
        t0 = rng.uniform(0, 5)
        if w.clearance(x, y, t0, 1.0) <= r + 1e-6:
            continue
        h, v, om = rng.uniform(-math.pi, math.pi), rng.uniform(0, 0.8), rng.uniform(-2, 2)
        c = w.first_contact(x, y, h, v, om, 0.5, r, t0)
        ts = np.linspace(0, 0.5, 2001)
        gaps = []
        for t in ts:
            px, py, _ = arc_point(x, y, h, v, om, t)
            gaps.append(w.clearance(px, py, t0 + t, 2.0) - r)
        gaps = np.array(gaps)
        first = np.nonzero(gaps < -1e-6)[0]
        if c is None:
            assert len(first) == 0
        else:
            checked += 1
            assert not len(first) or c.t <= ts[first[0]] + 1e-9
            px, py, _ = arc_point(x, y, h, v, om, c.t)
            assert w.clearance(px, py, t0 + c.t, 2.0) - r == pytest.approx(0.0, abs=1e-6)
    assert checked > 20


def test_set_cells_changes_the_truth_and_its_contacts():
    known = GridMap.from_occupancy(np.zeros((10, 10), bool), resolution=0.1)
    w = World(known)
    x, y = w.frame.to_world((2.0, 5.0))  # centre of cell (2, 5)
    assert w.first_contact(x, y, 0.0, 0.5, 0.0, 1.0, 0.04, 0.0) is None
    assert w.set_cells([(6, 5), (6, 5)], True) == 1
    assert bool(w.true.occupancy[5, 6]) and not bool(known.occupancy[5, 6])
    c = w.first_contact(x, y, 0.0, 0.5, 0.0, 1.0, 0.04, 0.0)
    assert c is not None and c.t == pytest.approx((0.4 - 0.05 - 0.04) / 0.5)
    assert w.set_cells([(6, 5)], False) == 1 and w.set_cells([(6, 5)], False) == 0
    assert w.first_contact(x, y, 0.0, 0.5, 0.0, 1.0, 0.04, 0.0) is None
    with pytest.raises(InvalidOption, match="10,0"):
        w.set_cells([(10, 0)], True)
