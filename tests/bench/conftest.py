"""Small generated benchmark suites: a seeded random map and scenario lines whose
optimal lengths come from the independent reference (scipy's Dijkstra)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import scipy.sparse.csgraph

from navlab import GridMap, save_map
from navlab.io import Scenario, write_scenarios
from tests.reference import csgraph


def make_suite(folder: Path, *, name: str = "rnd", size: tuple[int, int] = (24, 32),
               lines: int = 30, density: float = 0.2, seed: int = 7,
               scen_name: str | None = None) -> Path:
    """Write NAME.map and a .scen of `lines` reachable queries; return the .scen path.

    The scenario file is named like a MAPF one (NAME-random-1.scen) unless told, so
    the map is found through the rows' map column, not the file name.
    """
    h, w = size
    rng = np.random.default_rng(seed)
    occ = rng.random((h, w)) < density
    save_map(GridMap.from_occupancy(occ, name=name), folder / f"{name}.map")
    free = np.argwhere(~occ)  # [row, col]
    g = csgraph(occ)
    rows: list[Scenario] = []
    while len(rows) < lines:
        a, b = free[rng.integers(len(free), size=2)]
        start, goal = (int(a[1]), int(a[0])), (int(b[1]), int(b[0]))
        d = scipy.sparse.csgraph.dijkstra(g, indices=start[1] * w + start[0])
        opt = float(d[goal[1] * w + goal[0]])
        if not math.isfinite(opt):
            continue
        rows.append(Scenario(int(opt // 4), f"{name}.map", w, h, start, goal, opt))
    rows.sort(key=lambda s: s.bucket)
    scen = folder / (scen_name or f"{name}-random-1.scen")
    write_scenarios(scen, rows)
    return scen


@pytest.fixture
def small_scen(tmp_path: Path) -> Path:
    """A 24x32 random map with 30 scenario lines."""
    return make_suite(tmp_path)
