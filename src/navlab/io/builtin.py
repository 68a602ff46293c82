"""Built-in scenarios, shipped inside the package (users have no benchmark folder).

* The two 10x10 scenarios of a published comparison study ("A comparative study and
  evaluation of path planning algorithms in 2D environment", B.Sc. thesis, Daffodil
  International University, chapter 4), with the figures and paths it reports.
* MovingAI's ``arena.map`` (Dragon Age: Origins) with its scenario file and published
  optimal lengths.
* The robot scenario ``arena`` (:func:`arena_room`): a 3 m x 3 m room with a 0.5 m
  block at its centre, for a round robot planning in metres (not MovingAI's arena).
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from navlab.core.grid import GridMap
from navlab.core.problem import MoveModel

__all__ = [
    "MOVINGAI_MODEL",
    "STUDY_MODEL",
    "RobotScenario",
    "StudyScenario",
    "arena_room",
    "builtin_map",
    "data_path",
    "movingai_arena",
    "study_scenarios",
]

#: The study's cost model: 8 neighbours, every move costs 1, and (as its reported
#: paths show) diagonal moves may pass between two blocked cells.
STUDY_MODEL = MoveModel(connectivity=8, diagonal_cost=1.0, corner_cutting=True)
#: MovingAI's cost model: octile costs, no corner cutting.
MOVINGAI_MODEL = MoveModel()


def data_path(name: str) -> Path:
    """Path of a data file shipped with navlab (``arena.map``, ...)."""
    return Path(str(resources.files("navlab") / "data" / name))


@dataclass(frozen=True)
class StudyScenario:
    """One scenario of the comparison study, converted to navlab's cells.

    The study numbers cells from 1 with ``y`` growing upwards; navlab's cells are
    0-based with ``y`` (the row) growing downwards: ``(x, y) -> (x - 1, 10 - y)``.

    Attributes
    ----------
    name : str
    grid : GridMap
    start, goal : (int, int)
        navlab cells.
    reported_steps : dict
        Planner -> "nodes travelled" in the study's table (cells after the source,
        goal included; that is, moves).
    reported_paths : dict
        Planner -> the path the study's text lists, as navlab cells from the start
        to the goal inclusive.
    note : str
        The study's own inconsistencies, where the data file records any.
    """

    name: str
    grid: GridMap
    start: tuple[int, int]
    goal: tuple[int, int]
    reported_steps: dict[str, int] = field(default_factory=dict)
    reported_paths: dict[str, list[tuple[int, int]]] = field(default_factory=dict)
    note: str = ""


def _study_cell(p: list[int], height: int) -> tuple[int, int]:
    return (int(p[0]) - 1, height - int(p[1]))


def study_scenarios() -> list[StudyScenario]:
    """The study's two scenarios.

    Examples
    --------
    >>> s1, s2 = study_scenarios()
    >>> s1.grid.shape, s1.start, s1.goal, s1.reported_steps["astar"]
    ((10, 10), (0, 0), (9, 9), 11)
    """
    raw: dict[str, Any] = json.loads(data_path("comparison-study.json").read_text())
    w, h = raw["convention"]["grid"]
    out = []
    for sc in raw["scenarios"]:
        occ = np.zeros((h, w), dtype=bool)
        for p in sc["obstacles"]:
            x, y = _study_cell(p, h)
            occ[y, x] = True
        start = _study_cell(sc["source"], h)
        paths = {
            alg: [start] + [_study_cell(p, h) for p in cells]
            for alg, cells in sc.get("reported_paths", {}).items()
        }
        out.append(StudyScenario(
            name=sc["name"],
            grid=GridMap.from_occupancy(occ, name=sc["name"]),
            start=start,
            goal=_study_cell(sc["goal"], h),
            reported_steps={k: int(v) for k, v in sc["reported_nodes_travelled"].items()},
            reported_paths=paths,
            note=sc.get("note", ""),
        ))
    return out


def movingai_arena() -> tuple[GridMap, list[Any]]:
    """MovingAI's ``arena.map`` and its scenarios (with published optimal lengths).

    Examples
    --------
    >>> grid, scen = movingai_arena()
    >>> grid.shape, len(scen), scen[0].optimal
    ((49, 49), 130, 3.0)
    """
    from navlab.io import load_map, read_scenarios

    return load_map(data_path("arena.map")), read_scenarios(data_path("arena.map.scen"))


@dataclass(frozen=True)
class RobotScenario:
    """A map in metres with a round robot and a query in world coordinates.

    Attributes
    ----------
    name : str
        Scenario name (``"arena"``).
    grid : GridMap
        The map (with a resolution and an origin).
    radius : float
        Robot radius, metres.
    start_xy, goal_xy : (float, float)
        The query, metres, world frame.
    obstacles_xy : tuple of (x0, y0, x1, y1)
        The obstacles inside the room as world rectangles (metres), for checks that
        measure distances independently of the grid.
    description : str
    """

    name: str
    grid: GridMap
    radius: float
    start_xy: tuple[float, float]
    goal_xy: tuple[float, float]
    obstacles_xy: tuple[tuple[float, float, float, float], ...]
    description: str


def arena_room() -> RobotScenario:
    """The robot scenario ``arena``: a 3 m room, a 0.5 m block at its centre.

    The room spans ``[0, 3] x [0, 3]`` m in the world frame at 0.05 m per cell; its
    walls are a ring of obstacle cells just outside it (so the map is 62 x 62 cells
    with origin ``(-0.05, -0.05)``), and the block covers ``[1.25, 1.75]`` m on both
    axes. A robot of radius 0.15 m goes from ``(0.25, 0.25)`` to ``(2.75, 2.75)``.

    Examples
    --------
    >>> sc = arena_room()
    >>> sc.grid.shape, sc.grid.resolution, sc.radius, sc.start_xy, sc.goal_xy
    ((62, 62), 0.05, 0.15, (0.25, 0.25), (2.75, 2.75))
    >>> int(sc.grid.occupancy[1:-1, 1:-1].sum())      # the block: 10 x 10 cells
    100
    """
    occ = np.zeros((62, 62), dtype=bool)
    occ[0, :] = occ[-1, :] = occ[:, 0] = occ[:, -1] = True
    occ[26:36, 26:36] = True
    grid = GridMap.from_occupancy(occ, resolution=0.05, origin=(-0.05, -0.05, 0.0),
                                  name="arena room")
    return RobotScenario(
        name="arena",
        grid=grid,
        radius=0.15,
        start_xy=(0.25, 0.25),
        goal_xy=(2.75, 2.75),
        obstacles_xy=((1.25, 1.25, 1.75, 1.75),),
        description="3 m x 3 m room, 0.5 m x 0.5 m block at the centre, resolution "
        "0.05 m, robot radius 0.15 m",
    )


#: Built-in maps the command line accepts as ``builtin:NAME`` in place of a file.
BUILTIN_MAPS = ("arena", "study-1", "study-2")


def builtin_map(name: str) -> GridMap:
    """A built-in map by name (``navlab plan builtin:arena ...``).

    Examples
    --------
    ``study-1`` and ``study-2`` are the comparison study's two 10x10 scenarios (in
    navlab's cells: :func:`study_scenarios` has their endpoints).

    >>> builtin_map("arena").shape, builtin_map("study-2").shape
    ((62, 62), (10, 10))
    >>> builtin_map("room")
    Traceback (most recent call last):
    ...
    navlab.core.errors.InvalidOption: unknown built-in map 'room'; choose one of arena, ...
    """
    from navlab.core.errors import InvalidOption
    from navlab.core.suggest import unknown_name

    if name == "arena":
        return arena_room().grid
    if name in ("study-1", "study-2"):
        return study_scenarios()[int(name[-1]) - 1].grid
    raise InvalidOption(unknown_name("built-in map", name, BUILTIN_MAPS))
