"""Heading slices against the exact pose test and, for a disc, against inflation."""

from __future__ import annotations

import math

import numpy as np
import pytest

from navlab.core.errors import InvalidOption
from navlab.core.grid import GridMap
from navlab.cspace import inflate
from navlab.cspace.headings import heading_slices
from navlab.geometry.footprint import Footprint, poses_collide


@pytest.mark.parametrize("edge", [True, False])
def test_a_disc_gives_the_inflated_map_in_every_slice(edge):
    rng = np.random.default_rng(1)
    grid = GridMap.from_occupancy(rng.random((30, 40)) < 0.06, resolution=1.0)
    for r in (0.0, 0.5, 1.2, 2.7):
        cs = heading_slices(grid, Footprint.disc(r), 8, edge_is_wall=edge)
        want = inflate(grid, r, edge_is_wall=edge).occupancy
        assert cs.blocked.shape == (8, 30, 40)
        assert all((cs.blocked[k] == want).all() for k in range(8)), r


@pytest.mark.parametrize("spec", ["rect:6,2.4,1.5", "polygon:-1,-1;4,0;-1,1.5"])
def test_slices_are_the_exact_test_at_cell_centres_and_bin_headings(spec):
    rng = np.random.default_rng(2)
    occ = rng.random((25, 30)) < 0.05
    grid = GridMap.from_occupancy(occ)
    fp = Footprint.parse(spec)
    cs = heading_slices(grid, fp, 12)
    ys, xs = np.mgrid[0:25, 0:30]
    for k, th in enumerate(cs.angles):
        poses = np.column_stack([xs.ravel(), ys.ravel(), np.full(xs.size, th)])
        exact = poses_collide(occ, np.zeros(occ.shape), fp, poses).reshape(25, 30)
        assert (cs.blocked[k] == exact).all(), (spec, k)
    assert cs.slice_of(math.radians(31)) == 1 and cs.slice_of(-0.01) == 0
    assert ((cs.free_fraction() > 0) & (cs.free_fraction() < 1)).all()


def test_a_long_robot_fits_a_corridor_one_way_only():
    occ = np.ones((15, 30), bool)
    occ[6:9, :] = False                              # a 3-cell corridor along x
    cs = heading_slices(GridMap.from_occupancy(occ), Footprint.rect(6.0, 1.0), 4)
    assert cs.blocked[0, 7, 5:25].sum() == 0         # facing along it: free
    assert cs.blocked[1].all()                       # across it: nowhere


def test_bad_heading_counts():
    grid = GridMap.from_occupancy(np.zeros((3, 3), bool))
    for bad in (0, -3, 2.5, True):
        with pytest.raises(InvalidOption, match="headings must be an integer >= 1"):
            heading_slices(grid, Footprint.disc(0.0), bad)
