"""The 4-ary heap, as functions and as written out inside the best-first kernel."""

from __future__ import annotations

import heapq
import itertools
import math

import numpy as np
import scipy.sparse.csgraph
from hypothesis import given
from hypothesis import strategies as st

from navlab import GridMap, plan
from navlab.planners.graph import _core
from tests.reference import csgraph, free_cells

ops = st.lists(
    st.one_of(st.none(), st.integers(0, 20).map(float), st.floats(0, 100, allow_nan=False)),
    max_size=300,
)


@given(ops)
def test_heap_pops_in_the_order_of_heapq(seq):
    """Interleaved pushes (numbers) and pops (None) against Python's heapq."""
    push = _core.heap_push
    keys = np.empty(len(seq) + 1)
    vals = np.empty(len(seq) + 1, dtype=np.int32)
    ref: list[float] = []
    n = 0
    for i, key in enumerate(seq):
        if key is None:
            if not ref:
                continue
            top = keys[0]
            n = _core.heap_pop(keys, vals, n)
            assert top == heapq.heappop(ref)
        else:
            n = push(keys, vals, n, key, i)
            heapq.heappush(ref, key)
        assert n == len(ref)
    while n:
        top = keys[0]
        assert seq[vals[0]] == top
        n = _core.heap_pop(keys, vals, n)
        assert top == heapq.heappop(ref)


@given(st.lists(st.tuples(st.integers(0, 5), st.integers(-5, 0)), max_size=200))
def test_tie_heap_pops_lexicographically(items):
    keys = np.empty(len(items) + 1)
    sec = np.empty(len(items) + 1)
    vals = np.empty(len(items) + 1, dtype=np.int32)
    n = 0
    for i, (k, s) in enumerate(items):
        n = _core.heap_push_tie(keys, sec, vals, n, float(k), float(s), i)
    out = []
    while n:
        out.append((keys[0], sec[0]))
        n = _core.heap_pop_tie(keys, sec, vals, n)
    assert out == sorted((float(k), float(s)) for k, s in items)


@given(st.integers(2, 30), st.integers(2, 30), st.integers(0, 2**32 - 1), st.floats(0, 0.4))
def test_astar_expands_in_nondecreasing_f(h, w, seed, density):
    """With a consistent heuristic, A* closes nodes in nondecreasing f = g* + h.

    g* comes from the independent reference; this checks the heap written out in
    the kernel (octile costs with sqrt 2 diagonals take the heap, not the buckets).
    """
    rng = np.random.default_rng(seed)
    occ = rng.random((h, w)) < density
    cells = free_cells(occ)
    if len(cells) < 2:
        return
    start, goal = cells[0], cells[-1]
    grid = GridMap.from_occupancy(occ)
    r = plan(grid, start, goal, "astar", heuristic="octile", record=True)
    dist = scipy.sparse.csgraph.dijkstra(csgraph(occ), indices=start[1] * w + start[0])

    def octile(x, y):
        dx, dy = abs(x - goal[0]), abs(y - goal[1])
        return max(dx, dy) + (math.sqrt(2) - 1) * min(dx, dy)

    fs = [dist[y * w + x] + octile(x, y) for x, y in r.expansion_order]
    assert len(fs) == r.expanded > 0
    assert all(b >= a - 1e-9 for a, b in itertools.pairwise(fs))
