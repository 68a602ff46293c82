"""Built-in scenarios, shipped inside the package (users have no benchmark folder).

* The two 10x10 scenarios of a published comparison study ("A comparative study and
  evaluation of path planning algorithms in 2D environment", B.Sc. thesis, Daffodil
  International University, chapter 4), with the figures and paths it reports.
* MovingAI's ``arena.map`` (Dragon Age: Origins) with its scenario file and published
  optimal lengths.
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
    "StudyScenario",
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
