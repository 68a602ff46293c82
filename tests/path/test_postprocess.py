"""Simplification and smoothing: every output checked against an independently inflated map."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from navlab.core.errors import InvalidOption
from navlab.core.grid import GridMap
from navlab.cspace import CSpace
from navlab.geometry import segments_free
from navlab.geometry.raycast import segment_integrals
from navlab.path import (
    collapse_collinear,
    densify,
    path_length,
    postprocess,
    rdp,
    shortcut,
    smooth,
    thin,
    turning_angles,
)
from navlab.planners.objectives import plan_in_space
from tests.reference import disc_inflate, free_cells, sample, sampled_collision

RES = 0.1


@st.composite
def planned(draw, objective=None, max_side=16):
    """A found robot plan on a random map, with the independently inflated map."""
    h = draw(st.integers(3, max_side))
    w = draw(st.integers(3, max_side))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    occ = rng.random((h, w)) < draw(st.floats(0.0, 0.3))
    r_q = draw(st.integers(0, 5))
    blocked = disc_inflate(occ, r_q / 4)
    cells = free_cells(blocked)
    assume(len(cells) >= 2)
    s = cells[draw(st.integers(0, len(cells) - 1))]
    g = cells[draw(st.integers(0, len(cells) - 1))]
    objective = objective or draw(st.sampled_from(["shortest", "balanced", "safest"]))
    space = CSpace(GridMap.from_occupancy(occ, resolution=RES), r_q / 4 * RES)
    plan = plan_in_space(space, s, g, objective=objective)
    assume(plan.found)
    return plan, blocked


def is_subsequence(sub, seq):
    it = iter(map(tuple, np.asarray(seq, float).tolist()))
    return all(any(p == q for q in it) for p in map(tuple, np.asarray(sub, float).tolist()))


def check_valid(points, plan, blocked):
    path = plan.result.path
    assert tuple(points[0]) == tuple(path[0]) and tuple(points[-1]) == tuple(path[-1])
    # every sample 0.01 cells apart lies in a free cell of the independently inflated map
    assert sampled_collision(points, blocked, step=0.01) is None
    if plan.planning_grid is not plan.space.inflated:
        assert sampled_collision(points, plan.planning_grid.occupancy, step=0.01) is None


def cost_of(points, grid):
    p = np.asarray(points, float)
    if grid.cost is None:
        return path_length(p)
    return float(segment_integrals(grid.cost, p[:-1], p[1:]).sum())


@given(planned())
@settings(max_examples=150)
def test_shortcut_is_collision_free_minimal_and_never_costlier(case):
    plan, blocked = case
    grid = plan.planning_grid
    out = shortcut(plan.result.path, grid)
    check_valid(out, plan, blocked)
    assert is_subsequence(out, plan.result.path)
    assert cost_of(out, grid) <= cost_of(plan.result.path, grid) * (1 + 1e-9) + 1e-9
    # Fewest waypoints: breadth-first search over the visibility graph of the same points.
    pts = collapse_collinear(plan.result.path)
    n = len(pts)
    cum = np.concatenate([[0.0], np.cumsum(
        segment_integrals(grid.cost, pts[:-1], pts[1:]) if grid.cost is not None
        else np.hypot(*np.diff(pts, axis=0).T))])
    depth = {0: 0}
    frontier = [0]
    while frontier and n - 1 not in depth:
        nxt = []
        for i in frontier:
            for j in range(i + 1, n):
                if j in depth:
                    continue
                if j > i + 1:
                    if not segments_free(grid, pts[i], pts[j])[0]:
                        continue
                    c = (segment_integrals(grid.cost, pts[i], pts[j])[0]
                         if grid.cost is not None else np.hypot(*(pts[j] - pts[i])))
                    if c > (cum[j] - cum[i]) * (1 + 1e-9) + 1e-12:
                        continue
                depth[j] = depth[i] + 1
                nxt.append(j)
        frontier = nxt
    assert len(out) - 1 == depth[n - 1]


def rdp_reference(p, tol):
    """Textbook recursive Ramer-Douglas-Peucker."""
    if len(p) < 3:
        return list(range(len(p)))

    def dist(q, a, b):
        d = b - a
        if not d.any():
            return math.hypot(*(q - a))
        t = min(max(np.dot(q - a, d) / np.dot(d, d), 0.0), 1.0)
        return math.hypot(*(q - a - t * d))

    def rec(i, j):
        if j - i < 2:
            return [i, j]
        ds = [dist(p[k], p[i], p[j]) for k in range(i + 1, j)]
        k = int(np.argmax(ds))
        if ds[k] <= tol:
            return [i, j]
        m = i + 1 + k
        return rec(i, m)[:-1] + rec(m, j)

    return rec(0, len(p) - 1)


@given(st.integers(0, 2**32 - 1), st.integers(2, 40), st.floats(0.0, 3.0))
def test_plain_rdp_matches_the_textbook_recursion(seed, n, tol):
    p = np.cumsum(np.random.default_rng(seed).normal(size=(n, 2)), axis=0)
    got = rdp(p, tol)
    assert np.array_equal(got, p[rdp_reference(p, tol)])


@given(planned(), st.sampled_from([0.1, 0.5, 1.5, 4.0]))
@settings(max_examples=120)
def test_rdp_on_a_map_stays_collision_free_and_within_tolerance(case, tol):
    plan, blocked = case
    out = rdp(plan.result.path, tol, plan.planning_grid)
    check_valid(out, plan, blocked)
    assert is_subsequence(out, plan.result.path)
    # every dropped point is within the tolerance of the simplified path
    dense = sample(out, 0.01)
    for q in plan.result.path.astype(float):
        assert np.hypot(*(dense - q).T).min() <= tol + 0.01


@given(planned(), st.sampled_from([0.5, 1.0, 2.5, 6.0]))
@settings(max_examples=120)
def test_thin_stays_collision_free(case, spacing):
    plan, blocked = case
    out = thin(plan.result.path, spacing, plan.planning_grid)
    check_valid(out, plan, blocked)
    assert is_subsequence(out, plan.result.path)


@given(st.integers(0, 2**32 - 1), st.integers(3, 60), st.floats(0.1, 4.0))
def test_thin_without_obstacles_keeps_the_spacing(seed, n, spacing):
    p = np.cumsum(np.random.default_rng(seed).uniform(-1, 1, size=(n, 2)), axis=0)
    out = thin(p, spacing)
    d = np.hypot(*np.diff(out, axis=0).T)
    assert tuple(out[0]) == tuple(p[0]) and tuple(out[-1]) == tuple(p[-1])
    assert len(out) == 2 or np.all(d >= spacing - 1e-12)


@given(planned())
@settings(max_examples=100)
def test_smooth_never_leaves_free_cspace_and_straightens(case):
    plan, blocked = case
    raw = plan.result.path
    out = smooth(raw, plan.planning_grid)
    check_valid(out, plan, blocked)
    before = turning_angles(raw)
    after = turning_angles(out)
    if len(before):
        assert after.max(initial=0) <= before.max() + 1e-9
    assert path_length(out) <= path_length(raw) + 1e-6


@given(planned())
@settings(max_examples=60)
def test_pipeline_reports_each_step_and_stays_collision_free(case):
    plan, blocked = case
    out = postprocess(plan.result.path, plan.space, shortcut_path=True, rdp_tolerance_m=0.05,
                      smooth=True, min_spacing_m=0.2, grid=plan.planning_grid)
    assert [s.name for s in out.steps] == ["shortcut", "rdp", "smooth", "thin"]
    for a, b in itertools.pairwise(out.steps):
        assert a.after == b.before
    assert out.steps[0].before == plan.metrics
    check_valid(out.points, plan, blocked)
    assert out.metrics.collision_free
    assert out.metrics.min_clearance_m > plan.space.radius


def test_densify_keeps_the_geometry():
    p = np.array([[0, 0], [4, 0], [4, 2.5]], float)   # exact in binary: collinear stays exact
    d = densify(p, 1.0)
    assert np.all(np.hypot(*np.diff(d, axis=0).T) <= 1.0 + 1e-12)
    assert math.isclose(path_length(d), path_length(p))
    assert len(collapse_collinear(d)) == 3


@pytest.mark.parametrize("call, fragment", [
    (lambda g: shortcut([(0, 0), (4, 0)], g), "shortcut needs a collision-free path; segment 0"),
    (lambda g: smooth([(0, 0), (1, 1), (4, 0)], g), "smooth needs a collision-free path"),
    (lambda g: rdp([(0, 0), (1, 1)], -1), "RDP tolerance must be a number >= 0, got -1"),
    (lambda g: thin([(0, 0), (1, 1)], math.nan), "minimum spacing must be a number >= 0"),
    (lambda g: smooth([(0, 0), (1, 0), (2, 0)], g, weight_smooth=0.9), "weight_smooth must be"),
    (lambda g: densify([(0, 0), (1, 0)], 0), "max_step must be a positive number, got 0"),
])
def test_bad_input(call, fragment):
    occ = np.zeros((3, 5), bool)
    occ[0, 2] = True
    with pytest.raises(InvalidOption) as e:
        call(occ)
    assert fragment in str(e.value)


def test_inputs_are_not_modified():
    occ = np.zeros((6, 6), bool)
    p = np.array([[0.0, 0.0], [1.0, 1.0], [2.0, 1.0], [5.0, 5.0]])
    before = p.copy()
    for f in (lambda: shortcut(p, occ), lambda: rdp(p, 0.5, occ), lambda: thin(p, 2.0, occ),
              lambda: smooth(p, occ)):
        f()
        assert np.array_equal(p, before)
