"""navlab.explain: the step-by-step trace of the real kernels.

Checked against (1) a trace of A* worked out by hand on the comparison study's
second scenario, (2) navlab.plan itself (same expansions in the same order, the same
path) and (3) an independent shortest-path reference (scipy) for the g values that
Dijkstra and A* close with.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
import scipy.sparse.csgraph
from hypothesis import given, settings
from hypothesis import strategies as st

from navlab import GridMap, MoveModel, plan
from navlab.core.errors import InvalidOption
from navlab.explain import MAX_TRACE_CELLS, explain, format_trace
from navlab.io.builtin import STUDY_MODEL, study_scenarios
from tests.reference import csgraph

# ----------------------------------------------------------------------------------
# The hand-worked trace.
#
# The study's second scenario in navlab's cells (x = column, y = row from the top;
# the study's (x, y) is navlab's (x - 1, 10 - y)), '#' blocked, S = (0, 7), G = (9, 1):
#
#        x 0 1 2 3 4 5 6 7 8 9
#     y 0  . . . . . . # . . .
#       1  . # . # # . . . # G
#       2  . . # . # # . . . .
#       3  . # . . . . . # . #
#       4  . . # # . # . . . .
#       5  # . # . . . . . # #
#       6  . . # . # # # . # .
#       7  S # . # . . . # . .
#       8  . . . # . # . # # .
#       9  . . . . . . . . . .
#
# The study's cost model: 8 neighbours, every move costs 1, diagonal moves may pass
# between blocked cells. The heuristic is the exact free-space distance of that model,
# h = max(|9 - x|, |1 - y|) (octile with diagonal 1 is Chebyshev), f = g + h.
#
# With integer f, navlab's A* keeps OPEN as one stack per f value (newest first among
# equal f) and generates neighbours in the order E, W, S, N, SE, SW, NE, NW, where
# S is y + 1 (down the picture) and N is y - 1. A better path to an open node pushes
# it again into its new (lower) f bucket; the old entry is skipped.
#
# Worked by hand from the picture above (cell: g/h/f):
#
# 1. take S (0,7): 0/9/9. E (1,7) blocked; S (0,8): 1/9/10; N (0,6): 1/9/10;
#    SE (1,8): 1/8/9; NE (1,6): 1/8/9; W, SW, NW off the map.
#    OPEN: f=9 stack [(1,6), (1,8)], f=10 stack [(0,6), (0,8)].
# 2. take (1,6): 1/8/9. E (2,6), S (1,7), NE (2,5), NW (0,5) blocked; W (0,6) has
#    g 1 <= 2; SW (0,7) closed; N (1,5): 2/8/10; SE (2,7): 2/7/9.
# 3. take (2,7): 2/7/9. E (3,7), W (1,7), N (2,6), SE (3,8) blocked; NW (1,6)
#    closed; SW (1,8) has g 1; S (2,8): 3/7/10; NE (3,6): 3/6/9.
# 4. take (3,6): 3/6/9. N (3,5): 4/6/10; SE (4,7): 4/6/10; NE (4,5): 4/5/9.
# 5. take (4,5): 4/5/9. E (5,5): 5/4/9; N (4,4): 5/5/10; W (3,5) has g 4 <= 5.
# 6. take (5,5): 5/4/9. E (6,5): 6/4/10; NE (6,4): 6/3/9; NW (4,4) has g 5 <= 6.
# 7. take (6,4): 6/3/9. E (7,4): 7/3/10; N (6,3): 7/3/10; SE (7,5): 7/4/11;
#    NW (5,3): 7/4/11. Now the f=9 stack holds only (1,8), pushed in step 1.
# 8. take (1,8): 1/8/9. E (2,8) is open with g 3 (parent (2,7)): 1 + 1 = 2 < 3, so
#    g 3 -> 2, f 10 -> 9, parent (1,8); S (1,9): 2/8/10; SE (2,9): 2/8/10;
#    SW (0,9): 2/9/11.
# 9. take (2,8): 2/7/9 (its new entry). SE (3,9): 3/8/11; nothing else improves.
# 10. take (2,9): 2/8/10, the newest f=10 entry: nothing new or better.
HAND = [
    # (node, g, h, f, generated [(cell, g, h, f)], OPEN after the step [(cell, f)])
    ((0, 7), 0, 9, 9, [((0, 8), 1, 9, 10), ((0, 6), 1, 9, 10), ((1, 8), 1, 8, 9),
                       ((1, 6), 1, 8, 9)],
     [((1, 6), 9), ((1, 8), 9), ((0, 6), 10), ((0, 8), 10)]),
    ((1, 6), 1, 8, 9, [((1, 5), 2, 8, 10), ((2, 7), 2, 7, 9)],
     [((2, 7), 9), ((1, 8), 9), ((1, 5), 10), ((0, 6), 10), ((0, 8), 10)]),
    ((2, 7), 2, 7, 9, [((2, 8), 3, 7, 10), ((3, 6), 3, 6, 9)],
     [((3, 6), 9), ((1, 8), 9), ((2, 8), 10), ((1, 5), 10), ((0, 6), 10), ((0, 8), 10)]),
    ((3, 6), 3, 6, 9, [((3, 5), 4, 6, 10), ((4, 7), 4, 6, 10), ((4, 5), 4, 5, 9)],
     [((4, 5), 9), ((1, 8), 9), ((4, 7), 10), ((3, 5), 10), ((2, 8), 10), ((1, 5), 10),
      ((0, 6), 10), ((0, 8), 10)]),
    ((4, 5), 4, 5, 9, [((5, 5), 5, 4, 9), ((4, 4), 5, 5, 10)],
     [((5, 5), 9), ((1, 8), 9), ((4, 4), 10), ((4, 7), 10), ((3, 5), 10), ((2, 8), 10),
      ((1, 5), 10), ((0, 6), 10), ((0, 8), 10)]),
    ((5, 5), 5, 4, 9, [((6, 5), 6, 4, 10), ((6, 4), 6, 3, 9)],
     [((6, 4), 9), ((1, 8), 9), ((6, 5), 10), ((4, 4), 10), ((4, 7), 10), ((3, 5), 10),
      ((2, 8), 10), ((1, 5), 10), ((0, 6), 10), ((0, 8), 10)]),
    ((6, 4), 6, 3, 9, [((7, 4), 7, 3, 10), ((6, 3), 7, 3, 10), ((7, 5), 7, 4, 11),
                       ((5, 3), 7, 4, 11)],
     [((1, 8), 9), ((6, 3), 10), ((7, 4), 10), ((6, 5), 10), ((4, 4), 10), ((4, 7), 10),
      ((3, 5), 10), ((2, 8), 10), ((1, 5), 10), ((0, 6), 10), ((0, 8), 10), ((5, 3), 11),
      ((7, 5), 11)]),
    ((1, 8), 1, 8, 9, [((1, 9), 2, 8, 10), ((2, 9), 2, 8, 10), ((0, 9), 2, 9, 11)],
     [((2, 8), 9), ((2, 9), 10), ((1, 9), 10), ((6, 3), 10), ((7, 4), 10), ((6, 5), 10),
      ((4, 4), 10), ((4, 7), 10), ((3, 5), 10), ((1, 5), 10), ((0, 6), 10), ((0, 8), 10),
      ((0, 9), 11), ((5, 3), 11), ((7, 5), 11)]),
    ((2, 8), 2, 7, 9, [((3, 9), 3, 8, 11)],
     [((2, 9), 10), ((1, 9), 10), ((6, 3), 10), ((7, 4), 10), ((6, 5), 10), ((4, 4), 10),
      ((4, 7), 10), ((3, 5), 10), ((1, 5), 10), ((0, 6), 10), ((0, 8), 10), ((3, 9), 11),
      ((0, 9), 11), ((5, 3), 11), ((7, 5), 11)]),
    ((2, 9), 2, 8, 10, [],
     [((1, 9), 10), ((6, 3), 10), ((7, 4), 10), ((6, 5), 10), ((4, 4), 10), ((4, 7), 10),
      ((3, 5), 10), ((1, 5), 10), ((0, 6), 10), ((0, 8), 10), ((3, 9), 11), ((0, 9), 11),
      ((5, 3), 11), ((7, 5), 11)]),
]


def test_study_scenario_2_reproduces_the_hand_worked_astar_trace():
    sc = study_scenarios()[1]
    assert (sc.start, sc.goal) == ((0, 7), (9, 1))
    t = explain(sc.grid, sc.start, sc.goal, "astar", moves=STUDY_MODEL)
    closed: list[tuple[int, int]] = []
    for step, (node, g, h, f, generated, open_) in zip(t.steps[:len(HAND)], HAND, strict=True):
        assert (step.node.cell, step.node.g, step.node.h, step.node.f) == (node, g, h, f)
        assert [(e.cell, e.g, e.h, e.f) for e in step.generated] == generated
        assert [(e.cell, e.f) for e in step.open] == open_
        closed.append(node)
        assert step.closed == closed
    # step 8: the better path to (2,8), with the old and new g, f and parent
    (u,) = t.steps[7].updated
    assert (u.cell, u.old_g, u.g, u.old_f, u.f) == ((2, 8), 3, 2, 10, 9)
    assert (u.old_parent, u.parent) == ((2, 7), (1, 8))
    assert all(not s.updated for i, s in enumerate(t.steps[:10]) if i != 7)
    # the end: the study reports 11 moves for A*; the optimum under its own model is 10
    assert t.complete and t.cost == 10.0 and len(t.path) == 11
    assert t.path[0] == sc.start and t.path[-1] == sc.goal


# ---------------------------------------------------------------- against plan and scipy
CONFIGS = [
    ("bfs", {}), ("dfs", {}), ("dijkstra", {}), ("greedy", {}), ("astar", {}),
    ("astar", {"weight": 2.0}), ("astar", {"tie_break": "depth"}),
    ("astar", {"tie_break": "none"}), ("astar", {"heuristic": "euclidean"}),
    ("greedy", {"heuristic": "manhattan"}),
]
MOVES = [MoveModel(), MoveModel(connectivity=4), STUDY_MODEL, MoveModel(8, 1.5, False)]


def _h(name: str, moves: MoveModel, cell, goal) -> float:
    """The heuristics from their definitions (not navlab's code)."""
    dx, dy = abs(cell[0] - goal[0]), abs(cell[1] - goal[1])
    if name == "auto":
        name = "manhattan" if moves.connectivity == 4 else "octile"
    if name == "manhattan":
        return dx + dy
    if name == "euclidean":
        return math.hypot(dx, dy)
    d = moves.diagonal_cost  # octile
    return max(dx, dy) + (d - 1) * min(dx, dy) if d <= 2 else dx + dy


def _fill(points):
    """Every cell of a chain of JPS links: diagonal first, then straight.

    With jump-point pruning a link may be a diagonal run followed by a straight one
    (the diagonal's origin is the straight successor's parent); plain straight and
    diagonal links are the special cases.
    """
    out = [points[0]]
    for (ax, ay), (bx, by) in itertools.pairwise(points):
        dx, dy = (bx > ax) - (bx < ax), (by > ay) - (by < ay)
        x, y = ax, ay
        while x != bx and y != by:  # the diagonal part
            x, y = x + dx, y + dy
            out.append((x, y))
        while (x, y) != (bx, by):  # then straight
            x, y = x + (dx if x != bx else 0), y + (dy if y != by else 0)
            out.append((x, y))
    return out


@settings(max_examples=60)
@given(seed=st.integers(0, 2**32 - 1), h=st.integers(1, 7), w=st.integers(1, 7),
       density=st.sampled_from([0.0, 0.2, 0.35]))
def test_trace_is_the_planners_run(seed, h, w, density):
    rng = np.random.default_rng(seed)
    occ = rng.random((h, w)) < density
    ys, xs = np.nonzero(~occ)
    if len(xs) == 0:
        return
    i, j = rng.integers(len(xs), size=2)
    start, goal = (int(xs[i]), int(ys[i])), (int(xs[j]), int(ys[j]))
    grid = GridMap.from_occupancy(occ)
    for moves in MOVES:
        dist = scipy.sparse.csgraph.dijkstra(
            csgraph(occ, moves.connectivity, moves.diagonal_cost, moves.corner_cutting),
            indices=start[1] * w + start[0])
        jps_ok = moves.connectivity == 8 and not moves.corner_cutting and \
            1 < moves.diagonal_cost < 2
        for alg, kw in CONFIGS + ([("jps", {})] if jps_ok else []):
            t = explain(grid, start, goal, alg, moves=moves, **kw)
            mv = {"connectivity": moves.connectivity, "diagonal_cost": moves.diagonal_cost,
                  "corner_cutting": moves.corner_cutting}
            r = plan(grid, start, goal, alg, record=True, **mv, **kw)
            assert t.complete and r.found == (t.path is not None)
            # the same expansions, in the same order
            assert [s.node.cell for s in t.steps] == [tuple(c) for c in
                                                      r.expansion_order.tolist()]
            if start == goal:
                assert t.steps == [] and t.cost == 0.0
                continue
            prev = [start]
            parents = {}
            wg, wh = t.wg, t.wh
            for s in t.steps:
                assert s.node.cell == prev[0]  # the node taken is the head of OPEN
                prev = [e.cell for e in s.open] or [None]
                parents[s.node.cell] = s.node.parent
                for e in [s.node, *s.generated, *s.open]:
                    hh = 0.0 if alg in ("bfs", "dfs", "dijkstra") else _h(
                        kw.get("heuristic", "auto"), moves, e.cell, goal)
                    assert e.h == pytest.approx(hh)
                    assert e.f == pytest.approx(wg * e.g + wh * e.h)
                if alg == "dijkstra" or (alg == "astar" and not kw):
                    # closed with the optimal cost (scipy's Dijkstra on its own graph)
                    x, y = s.node.cell
                    assert s.node.g == pytest.approx(dist[y * w + x])
            if r.found:
                # the path traced back through the trace's own parent links
                chain, c = [], goal
                while c is not None:
                    chain.append(c)
                    c = parents[c]
                chain = chain[::-1]
                if alg == "jps":  # parent links join jump points: the cells between
                    chain = _fill(chain)
                assert chain == [tuple(p) for p in r.path.tolist()] == t.path
                assert t.steps[-1].goal_reached
                assert t.steps[-1].node.g == pytest.approx(r.cost) and t.cost == r.cost
            else:
                assert t.steps[-1].open == [] and not any(s.goal_reached for s in t.steps)


def test_steps_bound_and_size_limit():
    grid = GridMap.from_occupancy(np.zeros((40, 40), bool))
    assert grid.width * grid.height > MAX_TRACE_CELLS
    with pytest.raises(InvalidOption, match=r"40x40 = 1600 cells.*--steps"):
        explain(grid, (0, 0), (39, 39))
    t = explain(grid, (0, 0), (39, 39), max_steps=5)
    assert len(t.steps) == 5 and not t.complete
    assert t.cost == plan(grid, (0, 0), (39, 39)).cost
    with pytest.raises(InvalidOption, match="explain traces"):
        explain(grid, (0, 0), (1, 1), "bidirectional", max_steps=3)
    with pytest.raises(InvalidOption, match="jps needs an 8-connected grid"):
        explain(grid, (0, 0), (1, 1), "jps", moves=MoveModel(connectivity=4), max_steps=3)


def test_jps_steps_are_jump_points():
    # an open 1x8 corridor: from the start JPS jumps straight to the goal in one step
    grid = GridMap.from_occupancy(np.zeros((1, 8), bool))
    t = explain(grid, (0, 0), (7, 0), "jps")
    assert [s.node.cell for s in t.steps] == [(0, 0), (7, 0)]
    assert [(e.cell, e.g, e.parent) for e in t.steps[0].generated] == [((7, 0), 7.0, (0, 0))]
    assert t.path == [(x, 0) for x in range(8)] and t.cost == 7.0


def test_format_trace_prints_a_table_per_step():
    sc = study_scenarios()[1]
    t = explain(sc.grid, sc.start, sc.goal, "astar", moves=STUDY_MODEL)
    lines: list[str] = []
    format_trace(t, echo=lines.append, max_list=0)
    text = "\n".join(lines)
    assert text.count("\nstep ") == len(t.steps)
    assert "step 8: take 1,8 from OPEN  g=1 h=8 f=9 parent=0,7" in text
    assert "better  2,8   3 -> 2  7  10 -> 9  2,7 -> 1,8" in text
    assert "path traced back through the parents: 9,1 <- 8,2" in text
