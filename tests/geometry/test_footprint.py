"""Footprints against shapely: the exact pose test, the kernels, the parser's one-line errors."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely.geometry import Point, Polygon, box

from navlab.core.errors import InvalidOption
from navlab.core.grid import GridMap
from navlab.cspace.clearance import clearance_cells
from navlab.geometry.footprint import (
    Footprint,
    footprint_kernel,
    motion_step,
    poses_collide,
)


def placed(fp: Footprint, pose) -> shapely.Geometry:
    """The footprint at ``pose`` as a shapely shape, built here from the definition."""
    x, y, th = pose
    if fp.is_disc:
        return Point(x, y)
    c, s = math.cos(th), math.sin(th)
    # theta counter-clockwise as drawn, rows growing downwards
    return Polygon([(x + c * vx - s * vy, y - (s * vx + c * vy)) for vx, vy in fp.vertices])


def reference_collides(occ, fp, pose, pad=0.0):
    """Touches (closed) a blocked square or anything off the map, by shapely distances."""
    h, w = occ.shape
    shape = placed(fp, pose)
    reach = (fp.radius if fp.is_disc else 0.0) + pad
    inside_map = box(-0.5, -0.5, w - 0.5, h - 0.5)
    if not inside_map.contains(shape) or shape.distance(inside_map.exterior) <= reach:
        return True
    return any(box(x - 0.5, y - 0.5, x + 0.5, y + 0.5).distance(shape) <= reach
               for y, x in zip(*np.nonzero(occ), strict=True))


footprints = st.one_of(
    st.one_of(st.just(0.0), st.floats(0.05, 2.5)).map(Footprint.disc),
    st.tuples(st.floats(0.5, 5.0), st.floats(0.3, 3.0), st.floats(-1.5, 1.5)).map(
        lambda t: Footprint.rect(*t)),
    st.lists(st.floats(0.4, 2.5), min_size=3, max_size=7).map(
        # a star-shaped polygon about the pose point (simple by construction)
        lambda radii: Footprint.polygon([(r * math.cos(2 * math.pi * i / len(radii) + 0.3),
                                          r * math.sin(2 * math.pi * i / len(radii) + 0.3))
                                         for i, r in enumerate(radii)])),
)


@settings(max_examples=300, deadline=None)
@given(fp=footprints, seed=st.integers(0, 2**32 - 1), pad=st.sampled_from([0.0, 0.0, 0.3]))
def test_poses_collide_is_shapely_touching_the_blocked_squares(fp, seed, pad):
    rng = np.random.default_rng(seed)
    occ = rng.random((9, 11)) < 0.12
    clear = clearance_cells(GridMap.from_occupancy(occ), edge_is_wall=True)
    poses = np.column_stack([rng.uniform(-1, 11, 12), rng.uniform(-1, 9, 12),
                             rng.uniform(-math.pi, math.pi, 12)])
    got = poses_collide(occ, clear, fp, poses, pad=pad)
    slow = poses_collide(occ, np.zeros(occ.shape), fp, poses, pad=pad)  # no fast path
    want = [reference_collides(occ, fp, p, pad) for p in poses]
    assert got.tolist() == want
    assert slow.tolist() == want


@settings(max_examples=200, deadline=None)
@given(fp=footprints, seed=st.integers(0, 2**32 - 1))
def test_open_test_is_overlap_of_positive_area(fp, seed):
    rng = np.random.default_rng(seed)
    occ = np.zeros((9, 9), bool)
    occ[rng.integers(0, 9, 6), rng.integers(0, 9, 6)] = True
    poses = np.column_stack([rng.uniform(2, 6, 10), rng.uniform(2, 6, 10),
                             rng.uniform(-math.pi, math.pi, 10)])
    got = poses_collide(occ, np.zeros(occ.shape), fp, poses, closed=False)
    for p, hit in zip(poses, got, strict=True):
        shape = placed(fp, p)
        if fp.is_disc:
            # a point "overlaps" a square it lies strictly inside
            area = any(box(x - .5, y - .5, x + .5, y + .5).distance(shape) < fp.radius
                       or box(x - .5, y - .5, x + .5, y + .5).contains(shape)
                       for y, x in zip(*np.nonzero(occ), strict=True))
            edge = box(-0.5, -0.5, 8.5, 8.5).exterior
            off = edge.distance(shape) < fp.radius
        else:
            area = any(box(x - .5, y - .5, x + .5, y + .5).intersection(shape).area > 1e-12
                       for y, x in zip(*np.nonzero(occ), strict=True))
            off = shape.difference(box(-0.5, -0.5, 8.5, 8.5)).area > 1e-12
        assert hit == (area or off), (fp.spec, p.tolist())


def test_a_disc_footprint_is_the_radius_rule_of_inflate():
    rng = np.random.default_rng(3)
    occ = rng.random((20, 24)) < 0.1
    grid = GridMap.from_occupancy(occ, resolution=1.0)
    from navlab.cspace import inflate

    for r in (0.0, 0.7, 1.3, 2.2):
        cells = np.array([(x, y, 0.0) for y in range(20) for x in range(24)])
        got = poses_collide(occ, np.zeros(occ.shape), Footprint.disc(r), cells).reshape(20, 24)
        want = inflate(grid, r, edge_is_wall=True).occupancy
        assert (got == want).all(), r


def test_kernel_is_the_pose_test_at_offsets():
    fp = Footprint.rect(4.0, 1.6, 0.9)
    for th in (0.0, 0.4, math.pi / 2, 2.5):
        ker = footprint_kernel(fp, th)
        n = ker.shape[0] // 2
        for j in range(ker.shape[0]):
            for i in range(ker.shape[1]):
                occ = np.zeros((2 * n + 5, 2 * n + 5), bool)
                c = n + 2
                occ[c + j - n, c + i - n] = True
                hit = poses_collide(occ, np.zeros(occ.shape), fp, [(c, c, th)])[0]
                assert hit == ker[j, i]


def test_the_heading_is_counter_clockwise_as_drawn():
    # a long thin robot facing "north" (pi/2) reaches the rows above it, not below
    occ = np.zeros((11, 11), bool)
    occ[1, 5] = True                         # row 1: above the pose (5, 5)
    fp = Footprint.rect(3.0, 0.5, 2.5)       # nose 4 ahead of the pose point
    assert poses_collide(occ, np.zeros(occ.shape), fp, [(5, 5, math.pi / 2)])[0]
    assert not poses_collide(occ, np.zeros(occ.shape), fp, [(5, 5, -math.pi / 2)])[0]
    # the left of a robot facing east is up on the map
    left = Footprint.polygon([(0, 0.2), (0.5, 0.2), (0.5, 4.0), (0, 4.0)])
    assert poses_collide(occ, np.zeros(occ.shape), left, [(5, 5, 0.0)])[0]


def test_measures():
    fp = Footprint.rect(4.0, 2.0, 1.0)
    assert fp.area == pytest.approx(8.0)
    assert fp.circumscribed_radius == pytest.approx(math.hypot(3.0, 1.0))
    assert fp.inscribed_radius == pytest.approx(1.0)
    assert Footprint.rect(2.0, 2.0, 3.0).inscribed_radius == 0.0   # pose point outside
    assert Footprint.parse(fp.spec).vertices.tolist() == fp.vertices.tolist()
    tri = Footprint.polygon([(0, 0), (0, 1), (1, 0)])              # given clockwise
    assert tri.area == pytest.approx(0.5)                          # stored counter-clockwise
    assert motion_step(fp, 0.5) == (0.5, pytest.approx(0.5 / math.hypot(3.0, 1.0)))
    o = fp.outline((0.0, 0.0, math.pi / 2))
    assert o[0].tolist() == pytest.approx([1.0, -3.0])             # nose up the map
    assert fp.outline((0.0, 0.0, math.pi / 2), y_down=False)[0].tolist() == \
        pytest.approx([1.0, 3.0])


@pytest.mark.parametrize("spec, words", [
    ("rect:0,1", "LENGTH and WIDTH must be > 0"),
    ("rect:1", "rect takes LENGTH,WIDTH[,X_OFFSET]"),
    ("rect:a,b", "must be numbers"),
    ("disc:-1", "radius must be a number >= 0"),
    ("disc:nan", "must be finite"),
    ("polygon:0,0;1,1", "at least 3"),
    ("polygon:0,0;1,1;2,2", "no area"),
    ("polygon:0,0;2,2;2,0;0,2", "crosses itself"),
    ("polygon:0,0;1;0,1", "each corner is X,Y"),
    ("hexagon:1", "unknown kind 'hexagon'"),
    ("1.5", "must be written disc:R"),
])
def test_bad_footprints_get_one_line_naming_the_value(spec, words):
    with pytest.raises(InvalidOption) as e:
        Footprint.parse(spec)
    msg = str(e.value)
    assert words in msg and "\n" not in msg
    assert repr(spec) in msg


def test_bad_poses():
    with pytest.raises(InvalidOption, match="shape"):
        poses_collide(np.zeros((3, 3), bool), np.zeros((3, 3)), Footprint.disc(0), [(1, 2)])
    with pytest.raises(InvalidOption, match="finite"):
        poses_collide(np.zeros((3, 3), bool), np.zeros((3, 3)), Footprint.disc(0),
                      [(1, 2, math.nan)])
