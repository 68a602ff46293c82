from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from navlab import GridMap, InvalidOption


def test_from_occupancy_copies_and_freezes():
    occ = np.zeros((3, 4), bool)
    grid = GridMap.from_occupancy(occ)
    occ[0, 0] = True
    assert not grid.occupancy[0, 0]
    with pytest.raises(ValueError):
        grid.occupancy[0, 0] = True
    assert grid.shape == (3, 4) and grid.width == 4 and grid.height == 3


def test_numeric_occupancy_nonzero_is_obstacle():
    grid = GridMap.from_occupancy(np.array([[0, 2], [0.0, -1]]))
    assert grid.occupancy.tolist() == [[False, True], [False, True]]


@pytest.mark.parametrize("bad", [np.zeros(3), np.zeros((0, 3)), np.zeros((2, 2, 2)),
                                 np.array([["a", "b"]])])
def test_bad_occupancy(bad):
    with pytest.raises(InvalidOption):
        GridMap.from_occupancy(bad)


def test_cost_layer_validation():
    occ = np.array([[0, 1]], bool)
    g = GridMap(occ, cost=[[2.5, 0.0]])  # the blocked cell's cost does not matter
    assert g.cell_cost((0, 0)) == 2.5 and math.isinf(g.cell_cost((1, 0)))
    with pytest.raises(InvalidOption, match=r"cell 0,0 has 0.5"):
        GridMap(occ, cost=[[0.5, 1.0]])
    with pytest.raises(InvalidOption, match="nan"):
        GridMap(occ, cost=[[np.nan, 1.0]])
    with pytest.raises(InvalidOption, match="shape"):
        GridMap(occ, cost=np.ones((2, 2)))


@pytest.mark.parametrize("res", [0, -1, math.inf, math.nan])
def test_bad_resolution(res):
    with pytest.raises(InvalidOption, match="resolution"):
        GridMap(np.zeros((2, 2), bool), resolution=res)


def test_bad_origin():
    with pytest.raises(InvalidOption, match="origin"):
        GridMap(np.zeros((2, 2), bool), origin=(0, 0, 0, 0))
    assert GridMap(np.zeros((2, 2), bool), origin=(1, 2)).origin == (1.0, 2.0, 0.0)


def test_queries():
    grid = GridMap.from_occupancy(np.array([[0, 1, 0]], bool))
    assert grid.in_bounds((2, 0)) and not grid.in_bounds((3, 0)) and not grid.in_bounds((0, -1))
    assert grid.is_free((0, 0)) and not grid.is_free((1, 0)) and not grid.is_free((5, 5))


def test_world_needs_resolution():
    grid = GridMap.from_occupancy(np.zeros((2, 2), bool), name="room")
    with pytest.raises(InvalidOption, match="'room' has no resolution"):
        grid.cell_to_world((0, 0))
    with pytest.raises(InvalidOption):
        grid.world_to_cell((0.0, 0.0))


def test_world_follows_ros_lower_left_origin():
    grid = GridMap(np.zeros((4, 6), bool), resolution=0.5, origin=(10.0, -2.0, 0.0))
    # bottom-left cell (x=0, y=3) has its centre half a cell inside the origin corner
    assert grid.cell_to_world((0, 3)).tolist() == [10.25, -1.75]
    # top-right cell
    assert grid.cell_to_world((5, 0)).tolist() == [12.75, -0.25]
    assert grid.world_to_cell((10.01, -1.99)).tolist() == [0, 3]
    assert grid.world_to_cell((9.99, 0.0)).tolist()[0] == -1  # off the map, not clipped


@given(st.floats(0.01, 2.0), st.floats(-50, 50), st.floats(-50, 50), st.floats(-math.pi, math.pi),
       st.integers(0, 19), st.integers(0, 9))
def test_cell_world_round_trip(res, ox, oy, yaw, x, y):
    grid = GridMap(np.zeros((10, 20), bool), resolution=res, origin=(ox, oy, yaw))
    xy = grid.cell_to_world((x, y))
    assert grid.world_to_cell(xy).tolist() == [x, y]
    cells = np.array([[x, y], [0, 0], [19, 9]])
    assert grid.world_to_cell(grid.cell_to_world(cells)).tolist() == cells.tolist()


def test_yaw_rotates_about_the_origin():
    grid = GridMap(np.zeros((1, 2), bool), resolution=1.0, origin=(0.0, 0.0, math.pi / 2))
    np.testing.assert_allclose(grid.cell_to_world((1, 0)), [-0.5, 1.5], atol=1e-12)


def test_replace_makes_a_new_map():
    grid = GridMap.from_occupancy(np.zeros((2, 2), bool), cost=np.full((2, 2), 2.0))
    g2 = grid.replace(resolution=0.1, name="x")
    assert g2 is not grid and g2.resolution == 0.1 and grid.resolution is None
    assert g2.cost is not None and g2.cost[0, 0] == 2.0
    with pytest.raises(TypeError):
        grid.replace(colour="red")


def test_repr():
    grid = GridMap(np.eye(3, dtype=bool), resolution=0.05, name="eye")
    assert repr(grid) == "GridMap(3x3, 3 blocked, name='eye', resolution=0.05)"
