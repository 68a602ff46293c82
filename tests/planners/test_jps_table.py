"""JPS's jump-distance table against the scanning definition, cell by cell."""

from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from navlab import GridMap, MoveModel
from navlab.planners.graph.jps import build_jump_table
from navlab.planners.graph.space import grid_graph

# (dr, dc) of navlab's directions E, W, S, N, SE, SW, NE, NW
DIRS = [(0, 1), (0, -1), (1, 0), (-1, 0), (1, 1), (1, -1), (-1, 1), (-1, -1)]


def scan(occ, r, c, dr, dc):
    """Walk from (r, c) by plain loops: (+steps to a jump point) or (-free steps)."""
    h, w = occ.shape

    def free(y, x):
        return 0 <= y < h and 0 <= x < w and not occ[y, x]

    def can(y, x, ddr, ddc):
        if not free(y + ddr, x + ddc):
            return False
        return ddr == 0 or ddc == 0 or (free(y + ddr, x) and free(y, x + ddc))

    def straight_hit(y, x, ddr, ddc):
        """Steps from (y, x) along a straight move to a cell with a forced neighbour."""
        steps = 0
        while can(y, x, ddr, ddc):
            py, px = y, x
            y, x = y + ddr, x + ddc
            steps += 1
            for sy, sx in ((ddc, ddr), (-ddc, -ddr)):  # the two sides
                if free(y + sy, x + sx) and not free(py + sy, px + sx):
                    return steps
        return 0

    steps = 0
    y, x = r, c
    while can(y, x, dr, dc):
        y, x = y + dr, x + dc
        steps += 1
        if dr == 0 or dc == 0:
            for sy, sx in ((dc, dr), (-dc, -dr)):
                if free(y + sy, x + sx) and not free(y - dr + sy, x - dc + sx):
                    return steps
        elif straight_hit(y, x, 0, dc) or straight_hit(y, x, dr, 0):
            return steps
    return -steps


@given(st.integers(1, 14), st.integers(1, 14), st.integers(0, 2**32 - 1), st.floats(0, 0.6))
def test_jump_table_equals_scanning(h, w, seed, density):
    occ = np.random.default_rng(seed).random((h, w)) < density
    graph = grid_graph(GridMap.from_occupancy(occ), MoveModel())
    table = build_jump_table(graph)
    for r in range(h):
        for c in range(w):
            if occ[r, c]:
                continue
            x = graph.index((c, r))
            for k, (dr, dc) in enumerate(DIRS):
                assert table[k, x] == scan(occ, r, c, dr, dc), (r, c, k)
