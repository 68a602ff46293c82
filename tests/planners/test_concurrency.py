"""Queries from several threads on one map share its search graph, never a workspace."""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor

import numpy as np

from navlab import GridMap, plan
from tests.reference import free_cells


def test_threads_get_the_serial_answers():
    rng = np.random.default_rng(7)
    occ = rng.random((64, 64)) < 0.25
    grid = GridMap.from_occupancy(occ)
    cells = free_cells(occ)
    pairs = [(cells[i], cells[j]) for i, j in rng.integers(len(cells), size=(120, 2))]
    algorithms = ["astar", "jps", "dijkstra", "bidirectional", "bfs"]
    jobs = [(a, s, g) for a in algorithms for s, g in pairs]

    def run(job):
        a, s, g = job
        r = plan(grid, s, g, a)
        return r.status, r.cost, r.path.tolist()

    serial = [run(j) for j in jobs]
    with ThreadPoolExecutor(max_workers=4) as pool:
        threaded = list(pool.map(run, jobs))
    assert threaded == serial
