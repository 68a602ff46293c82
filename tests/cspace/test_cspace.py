"""Inflation, clearance and ROS cost bands against brute force on random maps."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from navlab.core.errors import InvalidOption
from navlab.core.grid import GridMap
from navlab.cspace import (
    INSCRIBED_INFLATED_OBSTACLE,
    LETHAL_OBSTACLE,
    CSpace,
    clearance,
    clearance_cells,
    costmap_2d,
    inflate,
)
from navlab.cspace.clearance import nearest_obstacle_points
from tests.reference import disc_inflate, point_clearance, square_clearance

RESOLUTIONS = [0.05, 0.1, 0.25, 1.0]


@st.composite
def maps(draw, max_side=14):
    h = draw(st.integers(1, max_side))
    w = draw(st.integers(1, max_side))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    occ = rng.random((h, w)) < draw(st.floats(0.0, 0.5))
    res = draw(st.sampled_from(RESOLUTIONS))
    return GridMap.from_occupancy(occ, resolution=res)


@given(maps(), st.booleans())
def test_clearance_is_the_distance_to_the_nearest_obstacle_square(grid, edge):
    got = clearance_cells(grid, edge_is_wall=edge)
    ref = square_clearance(grid.occupancy, edge)
    assert np.array_equal(np.isinf(got), np.isinf(ref))
    fin = np.isfinite(ref)
    np.testing.assert_allclose(got[fin], ref[fin], atol=1e-9)
    np.testing.assert_allclose(clearance(grid, edge_is_wall=edge)[fin],
                               ref[fin] * grid.resolution, atol=1e-9)


@given(maps(), st.integers(0, 16), st.booleans())
def test_inflation_matches_the_brute_force_disc_check(grid, quarter_cells, edge):
    # Radii on a quarter-cell grid hit the boundary cases (distance == radius) exactly.
    radius = quarter_cells / 4 * grid.resolution
    got = inflate(grid, radius, edge_is_wall=edge)
    ref = disc_inflate(grid.occupancy, quarter_cells / 4, edge)
    assert np.array_equal(got.occupancy, ref), (radius, np.argwhere(got.occupancy != ref))
    assert got.resolution == grid.resolution and got.origin == grid.origin


@given(maps(), st.floats(0.0, 3.0), st.booleans())
def test_inflation_at_any_radius_matches_brute_force(grid, radius_cells, edge):
    got = inflate(grid, radius_cells * grid.resolution, edge_is_wall=edge).occupancy
    ref = disc_inflate(grid.occupancy, radius_cells, edge)
    # Only a cell at exactly the radius (up to rounding of the metres) may differ.
    c = square_clearance(grid.occupancy, edge)
    differ = got != ref
    assert np.all(np.abs(c[differ] - radius_cells) < 1e-6)


def ros_reference(d_m, inscribed, inflation, k):
    """costmap_2d's computeCost, written out per cell."""
    out = np.zeros(d_m.shape, np.uint8)
    for idx, d in np.ndenumerate(d_m):
        if d == 0:
            out[idx] = 254
        elif d <= inscribed + 1e-12:
            out[idx] = 253
        elif d <= inflation + 1e-12:
            out[idx] = int(252 * math.exp(-k * (d - inscribed)))
        else:
            out[idx] = 0
    return out


@given(maps(), st.integers(0, 8), st.integers(0, 12), st.sampled_from([0.0, 1.0, 10.0, 25.0]))
def test_costmap_bands_match_the_ros_formula(grid, r_q, extra_q, k):
    res = grid.resolution
    inscribed = r_q / 4 * res
    inflation = inscribed + extra_q / 4 * res
    got = costmap_2d(grid, inscribed, inflation_radius=inflation, cost_scaling_factor=k)
    d = square_clearance(grid.occupancy) * res
    ref = ros_reference(d, inscribed, inflation, k)
    # the exponential may round across an integer: allow one level there, nowhere else
    diff = np.abs(got.astype(int) - ref.astype(int))
    assert diff.max(initial=0) <= 1
    assert np.array_equal(got >= INSCRIBED_INFLATED_OBSTACLE, ref >= INSCRIBED_INFLATED_OBSTACLE)
    assert np.array_equal(got == LETHAL_OBSTACLE, grid.occupancy)


@given(maps(), st.integers(0, 8), st.sampled_from([0.0, 0.5, 2.0, 20.0]))
def test_safety_grid_cost_is_one_plus_weighted_normalised_cost(grid, r_q, weight):
    res = grid.resolution
    radius = r_q / 4 * res
    space = CSpace(grid, radius)
    planning = space.safety_grid(weight, inflation_radius=radius + 3 * res)
    d = square_clearance(grid.occupancy) * res
    free = ~disc_inflate(grid.occupancy, r_q / 4)
    s = np.where(d <= radius + 3 * res + 1e-12, np.exp(-10.0 * (d - radius)), 0.0)
    assert np.array_equal(planning.occupancy, ~free)
    np.testing.assert_allclose(planning.cost[free], 1.0 + weight * s[free], rtol=1e-12)
    assert np.all(planning.cost[free] >= 1.0)


@given(maps(), st.booleans())
@settings(max_examples=60)
def test_nearest_obstacle_point_is_at_the_clearance(grid, edge):
    c = clearance_cells(grid, edge_is_wall=edge)
    cells = np.argwhere(np.isfinite(c))[:, ::-1]
    if len(cells) == 0:
        return
    q = nearest_obstacle_points(grid, cells, edge_is_wall=edge)
    d = np.hypot(*(q - cells).T)
    np.testing.assert_allclose(d, c[cells[:, 1], cells[:, 0]], atol=1e-9)
    # the point lies on an obstacle (its clearance is 0)
    np.testing.assert_allclose(point_clearance(q, grid.occupancy, edge), 0.0, atol=1e-9)


def test_inputs_are_not_modified_and_layers_are_new_readonly_maps():
    occ = np.zeros((6, 6), bool)
    occ[2, 3] = True
    grid = GridMap.from_occupancy(occ, resolution=0.1, origin=(1.0, 2.0, 0.0), name="m")
    space = CSpace(grid, 0.15)
    assert np.array_equal(grid.occupancy, occ)
    assert space.inflated is not grid and not space.inflated.occupancy.flags.writeable
    assert not space.clearance_cells.flags.writeable
    assert space.inflated.origin == grid.origin and space.inflated.name == "m inflated 0.15 m"


def test_edge_is_wall_inflates_from_the_border_and_no_obstacle_means_infinite_clearance():
    grid = GridMap.from_occupancy(np.zeros((5, 5), bool), resolution=1.0)
    assert np.all(np.isinf(clearance_cells(grid)))
    assert not inflate(grid, 2.0).occupancy.any()
    walled = inflate(grid, 1.0, edge_is_wall=True).occupancy
    assert walled.sum() == 25 - 9 and not walled[1:4, 1:4].any()


@pytest.mark.parametrize("call, fragment", [
    (lambda g: inflate(g, -0.1), "radius must be a number >= 0 (metres), got -0.1"),
    (lambda g: inflate(g, math.nan), "radius must be a finite number, got nan"),
    (lambda g: inflate(g.replace(resolution=None), 0.2), "has no resolution"),
    (lambda g: costmap_2d(g, 0.3, inflation_radius=0.2), "inflation_radius 0.2 m is less than"),
    (lambda g: costmap_2d(g, 0.1, cost_scaling_factor=-1), "cost_scaling_factor must be >= 0"),
    (lambda g: CSpace(g, 0.1).safety_grid(-1), "safety_weight must be a number >= 0, got -1"),
    (lambda g: clearance(g.replace(resolution=None)), "no resolution"),
])
def test_bad_input_is_an_error_naming_the_value(call, fragment):
    grid = GridMap.from_occupancy(np.eye(4, dtype=bool), resolution=0.1, name="eye")
    with pytest.raises(InvalidOption, match=None) as e:
        call(grid)
    assert fragment in str(e.value)


def test_radius_zero_needs_no_resolution():
    grid = GridMap.from_occupancy(np.eye(3, dtype=bool))
    assert np.array_equal(inflate(grid, 0.0).occupancy, grid.occupancy)
