"""JPS with jump-point pruning, the compact (int8, escape-coded) table and the batch entry.

References: scipy's Dijkstra on a graph built from the occupancy with plain loops
(tests.reference), main's exact int16 table (itself tested against scanning in
test_jps_table.py), and ``plan`` for the compiled batch loop.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from navlab import GridMap, InvalidOption, MoveModel, plan
from navlab.planners.graph import _core, _jps
from navlab.planners.graph.jps import JpsMap, build_compact_table, build_jump_table, jps_map
from navlab.planners.graph.space import grid_graph
from tests.reference import assert_valid_path, distance, free_cells


def decode(table, x, k, lim, esc, wp):
    """The exact entry of a compact table by the escape rule, in plain Python."""
    dr, dc = int(_core.DR[k]), int(_core.DC[k])
    step = dr * wp + dc
    total = 0
    v = int(table[x, k])
    while v == esc:
        total += lim
        x += lim * step
        v = int(table[x, k])
    return total + v if v > 0 else v - total


@st.composite
def maps(draw, max_side=24):
    h = draw(st.integers(1, max_side))
    w = draw(st.integers(1, max_side))
    seed = draw(st.integers(0, 2**32 - 1))
    density = draw(st.floats(0.0, 0.5))
    occ = np.random.default_rng(seed).random((h, w)) < density
    cells = free_cells(occ)
    if not cells:
        occ[0, 0] = False
        cells = [(0, 0)]
    s = cells[draw(st.integers(0, len(cells) - 1))]
    g = cells[draw(st.integers(0, len(cells) - 1))]
    return occ, s, g


def _long_map(seed: int, h: int = 9, w: int = 600) -> np.ndarray:
    """An open strip 600 wide with a few posts: straight and diagonal runs past 127 cells."""
    rng = np.random.default_rng(seed)
    occ = np.zeros((h, w), bool)
    for c in rng.choice(w, size=6, replace=False):
        occ[rng.integers(h), c] = True
    return occ


@given(maps(14))
def test_compact_table_decodes_to_the_exact_table(case):
    occ, _, _ = case
    graph = grid_graph(GridMap.from_occupancy(occ), MoveModel())
    exact = build_jump_table(graph)
    for dtype, lim, esc in ((np.int8, 127, -128), (np.int16, 32767, -32768)):
        table = build_compact_table(graph, dtype)
        assert table.shape == (graph.n, 8) and table.dtype == dtype
        for x in range(graph.n):
            for k in range(8):
                assert decode(table, x, k, lim, esc, graph.wp) == exact[k, x], (x, k)


@pytest.mark.parametrize("shape", [(9, 600), (600, 9), (300, 300)])
def test_int8_escape_codes_decode_on_long_jumps(shape):
    occ = _long_map(1, *shape) if shape[0] != shape[1] else np.zeros(shape, bool)
    graph = grid_graph(GridMap.from_occupancy(occ), MoveModel())
    exact = build_jump_table(graph)
    table = build_compact_table(graph, np.int8)
    assert table.nbytes == 8 * graph.n
    assert (np.abs(exact) > 127).any() and (table == -128).any()  # escapes are exercised
    rows = np.flatnonzero((table == -128).any(axis=1))
    for x in rows[:: max(1, len(rows) // 400)]:
        for k in range(8):
            assert decode(table, x, k, 127, -128, graph.wp) == exact[k, x]


@given(maps(), st.booleans())
def test_jps_cost_equals_reference_optimum(case, pruning):
    occ, s, g = case
    grid = GridMap.from_occupancy(occ)
    ref = distance(occ, s, g)
    r = plan(grid, s, g, algorithm="jps", pruning=pruning)
    if math.isinf(ref):
        assert not r.found and len(r.path) == 0
        return
    assert r.found and math.isclose(r.cost, ref, rel_tol=1e-9, abs_tol=1e-9), (r.cost, ref)
    assert_valid_path(grid, r)
    assert tuple(r.path[0]) == s and tuple(r.path[-1]) == g


@given(maps(40), st.sampled_from([1.2, math.sqrt(2), 1.9]))
def test_pruned_jps_equals_astar_on_bigger_maps(case, diagonal_cost):
    occ, s, g = case
    grid = GridMap.from_occupancy(occ)
    a = plan(grid, s, g, algorithm="astar", diagonal_cost=diagonal_cost)
    j = plan(grid, s, g, algorithm="jps", diagonal_cost=diagonal_cost)
    assert j.found == a.found
    if a.found:
        assert math.isclose(j.cost, a.cost, rel_tol=1e-9), (j.cost, a.cost)
        assert_valid_path(grid, j, diagonal_cost=diagonal_cost)


@pytest.mark.parametrize(("seed", "shape"), [(0, (9, 600)), (1, (9, 600)), (2, (600, 9)),
                                             (3, (300, 300))])
def test_int8_table_answers_equal_int16_on_long_jumps(seed, shape):
    """Long straight (and, on 300x300, diagonal) jumps: int8 with escapes equals int16 and A*."""
    occ = _long_map(seed, *shape)
    grid = GridMap.from_occupancy(occ)
    graph = grid_graph(grid, MoveModel())
    cells = free_cells(occ)
    rng = np.random.default_rng(seed)
    pairs = [(cells[i], cells[j]) for i, j in rng.integers(len(cells), size=(30, 2))]
    starts = np.array([graph.index(a) for a, _ in pairs], dtype=np.int64)
    goals = np.array([graph.index(b) for _, b in pairs], dtype=np.int64)
    out = {}
    for dtype in (np.int8, np.int16):
        jm = JpsMap(graph, dtype)
        for prune in (True, False):
            cost = np.empty(len(pairs))
            exp = np.empty(len(pairs), dtype=np.int64)
            n = graph.n
            _jps.jps_batch(jm.table, jm.wp, jm.diag, jm.diag_k, jm.esc, jm.lim, jm.margin, prune,
                           starts, goals, np.empty(n), np.empty(n, np.int32),
                           np.zeros(n, np.uint32), np.uint32(0), np.empty(16),
                           np.empty(16, np.int32), cost, exp, False)
            out[dtype, prune] = (cost, exp)
    for prune in (True, False):
        assert np.array_equal(out[np.int8, prune][0], out[np.int16, prune][0])
        assert np.array_equal(out[np.int8, prune][1], out[np.int16, prune][1])
    for i, (a, b) in enumerate(pairs):
        ref = plan(grid, a, b, algorithm="astar")
        assert math.isclose(out[np.int8, True][0][i], ref.cost, rel_tol=1e-9)
        j = plan(grid, a, b, algorithm="jps")
        assert j.cost == out[np.int8, True][0][i]
        assert_valid_path(grid, j)


def test_batch_entry_equals_plan():
    """jps_batch (one compiled call, heap grown inside) gives plan's costs, counts and paths."""
    rng = np.random.default_rng(5)
    occ = rng.random((70, 90)) < 0.25
    grid = GridMap.from_occupancy(occ)
    graph = grid_graph(grid, MoveModel())
    jm = jps_map(graph)
    cells = free_cells(occ)
    pairs = [(cells[i], cells[j]) for i, j in rng.integers(len(cells), size=(60, 2))]
    pairs.append((cells[0], cells[0]))
    starts = np.array([graph.index(a) for a, _ in pairs], dtype=np.int64)
    goals = np.array([graph.index(b) for _, b in pairs], dtype=np.int64)
    n = graph.n
    cost = np.empty(len(pairs))
    exp = np.empty(len(pairs), dtype=np.int64)
    _gen, keys, _vals, flat, off = _jps.jps_batch(
        jm.table, jm.wp, jm.diag, jm.diag_k, jm.esc, jm.lim, jm.margin, True, starts, goals,
        np.empty(n), np.empty(n, np.int32), np.zeros(n, np.uint32), np.uint32(0),
        np.empty(4), np.empty(4, np.int32), cost, exp, True)
    assert keys.shape[0] > 4  # the heap grew inside the compiled call
    for i, (a, b) in enumerate(pairs):
        r = plan(grid, a, b, algorithm="jps")
        assert r.found == math.isfinite(cost[i])
        if not r.found:
            assert off[i + 1] == off[i]
            continue
        assert r.cost == cost[i] and r.expanded == exp[i]
        assert np.array_equal(graph.cells(flat[off[i]:off[i + 1]]), r.path)


def test_pruning_saves_expansions_on_an_open_room():
    """On a room with pillars, intermediate points dominate classic JPS's open list."""
    occ = np.zeros((60, 60), bool)
    occ[5::10, 5::10] = True
    grid = GridMap.from_occupancy(occ)
    pairs = [((0, 0), (59, 57)), ((2, 58), (57, 1)), ((30, 0), (31, 59))]
    for s, g in pairs:
        on = plan(grid, s, g, algorithm="jps")
        off = plan(grid, s, g, algorithm="jps", pruning=False)
        assert on.cost == pytest.approx(off.cost, rel=1e-12)
        assert on.expanded < off.expanded


@pytest.mark.parametrize("bad", ["yes", 1, None])
def test_bad_pruning_value_is_an_invalid_option(bad):
    grid = GridMap.from_occupancy(np.zeros((3, 3), bool))
    with pytest.raises(InvalidOption, match=r"pruning must be true or false, not"):
        plan(grid, (0, 0), (2, 2), algorithm="jps", pruning=bad)


def test_table_dtype_is_checked():
    graph = grid_graph(GridMap.from_occupancy(np.zeros((3, 3), bool)), MoveModel())
    with pytest.raises(InvalidOption, match="int8 or int16, not float64"):
        build_compact_table(graph, np.float64)


@given(seed=st.integers(0, 2**32 - 1), links=st.integers(0, 30))
def test_jps_cells_equal_the_filled_path_and_its_summary(seed, links):
    # jps_cells walks the links (diagonal run, then straight run) writing cells as it
    # goes; the reference fills every padded index (jps_fill) and summarises them
    # (path_summary, a division per off-row step): cells, cost to the bit, length
    rng = np.random.default_rng(seed)
    wp = 203
    parent = np.full(wp * wp, -2, dtype=np.int32)
    r, c = 101, 101
    root = a = r * wp + c
    parent[root] = -1
    used = {root}
    for _ in range(links):
        nd, ns = (int(v) for v in rng.integers(0, 4, 2))
        if nd + ns == 0:
            continue
        sr, sc = (int(v) for v in rng.choice([-1, 1], 2))
        vertical = bool(rng.integers(2))
        br = r + sr * nd + (sr * ns if vertical else 0)
        bc = c + sc * nd + (0 if vertical else sc * ns)
        b = br * wp + bc
        if b in used:
            continue
        parent[b] = a
        used.add(b)
        a, r, c = b, br, bc
    goal = a
    m = _jps.jps_path_length(parent, goal, wp)
    idx = np.empty(m, dtype=np.int64)
    _jps.jps_fill(parent, goal, wp, idx)
    ref_cells, ref_cost, ref_length = _core.path_summary(idx, wp, 1.5, np.ones(1), False)
    cells = np.full((m + 3, 2), -7, dtype=np.int64)
    cost, length, k = _jps.jps_cells(parent, goal, wp, 1.5, cells, 2, True)
    assert k == m
    np.testing.assert_array_equal(cells[2:2 + m], ref_cells)
    assert (cells[:2] == -7).all() and (cells[2 + m:] == -7).all()  # nothing outside
    assert cost == ref_cost and length == ref_length
    assert _jps.jps_cells(parent, goal, wp, 1.5, cells[:0], 0, False) == (cost, length, m)
