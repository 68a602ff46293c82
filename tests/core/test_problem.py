from __future__ import annotations

import math

import numpy as np
import pytest

from navlab import Budget, GoalInvalid, GridMap, InvalidOption, MoveModel, Problem, StartInvalid


def test_move_model_validation():
    assert MoveModel(diagonal_cost=1).diagonal_cost == 1.0
    for bad in (0.5, math.inf, math.nan, True, "1"):
        with pytest.raises(InvalidOption, match="diagonal_cost"):
            MoveModel(diagonal_cost=bad)
    for bad in (0, 6, True):
        with pytest.raises(InvalidOption, match="connectivity"):
            MoveModel(connectivity=bad)
    assert MoveModel(connectivity=4).uniform_steps and MoveModel(diagonal_cost=1).uniform_steps
    assert not MoveModel().uniform_steps


def test_problem_endpoints():
    grid = GridMap.from_occupancy(np.array([[0, 1, 0]], bool))
    with pytest.raises(StartInvalid, match=r"start 1,0 is on an obstacle"):
        Problem(grid, (1, 0), (0, 0))
    with pytest.raises(GoalInvalid, match=r"goal 3,0 is outside the 3x1 map"):
        Problem(grid, (0, 0), (3, 0))
    with pytest.raises(InvalidOption, match="start must be a cell"):
        Problem(grid, (0.5, 0), (0, 0))
    with pytest.raises(InvalidOption, match="goal must be a cell"):
        Problem(grid, (0, 0), (0, 0, 0))
    p = Problem(grid, np.array([0, 0]), (2, 0))
    assert p.start == (0, 0) and isinstance(p.start[0], int)


def test_budget_validation():
    with pytest.raises(InvalidOption):
        Budget(max_expansions=-1)
    with pytest.raises(InvalidOption):
        Budget(time_limit=0)
    assert Budget(max_expansions=0).max_expansions == 0
