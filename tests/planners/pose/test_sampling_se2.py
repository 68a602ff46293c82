"""The sampling planners in (x, y, theta) (``steering`` dubins or reeds-shepp).

Every path is checked from its poses alone with Hybrid A*'s checks (``check_car_path``:
the footprint clear of every obstacle square, a car's motion along the heading, no
turn tighter than the radius, no shorter than the curve between its ends, the goal
pose reached); the compiled curves and lower bounds against :mod:`navlab.curves`.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from navlab import GridMap, PlanStatus, Problem, plan
from navlab.core.errors import InvalidOption
from navlab.curves import dubins, dubins_length, reeds_shepp, reeds_shepp_length
from navlab.geometry.footprint import Footprint, poses_collide
from navlab.planners.pose import sampling as se2
from tests.planners.pose.test_hybrid_astar import check_car_path

PLANNERS = ("rrt", "rrt-star", "informed-rrt-star", "prm")
KINEMATICS = {"dubins": "car-forward", "reeds-shepp": "car"}


def _budget(name: str) -> dict:
    return {"nodes": 150, "iterations": 600} if name == "prm" else {"iterations": 400}


@st.composite
def car_problems(draw):
    h, w = draw(st.integers(14, 24)), draw(st.integers(14, 28))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    occ = np.zeros((h, w), bool)
    for _ in range(draw(st.integers(0, 5))):       # a few boxes
        x, y = rng.integers(0, w), rng.integers(0, h)
        occ[y:y + rng.integers(1, 5), x:x + rng.integers(1, 5)] = True
    fp = draw(st.sampled_from(["disc:0", "disc:0.8", "rect:3,1.5,0.7", "rect:2.5,1.2"]))
    radius = draw(st.sampled_from([2.0, 3.0]))
    fpp = Footprint.parse(fp)
    free = np.argwhere(~occ)
    rng.shuffle(free)
    pick = []
    for y, x in free:
        th = float(rng.uniform(-math.pi, math.pi))
        if not poses_collide(occ, np.zeros(occ.shape), fpp, [(x, y, th)], pad=0.25)[0]:
            pick.append((int(x), int(y), th))
        if len(pick) == 2:
            break
    if len(pick) < 2:
        occ[:] = False
        pick = [(3, 3, 0.0), (w - 4, h - 4, 1.0)]
    return (occ, fp, radius, pick[0], pick[1], draw(st.booleans()),
            draw(st.sampled_from(PLANNERS)), draw(st.sampled_from(["dubins", "reeds-shepp"])),
            draw(st.integers(0, 50)))


@settings(max_examples=40, deadline=None)
@given(car_problems())
def test_every_path_is_a_collision_free_car_path_to_the_goal_pose(case):
    occ, fp, radius, s, g, goal_free, name, steering, seed = case
    grid = GridMap.from_occupancy(occ)
    r = plan(grid, s[:2], g[:2], name, steering=steering, min_turn_radius=radius,
             footprint=fp, start_heading=s[2], goal_heading=None if goal_free else g[2],
             seed=seed, **_budget(name))
    if not r.found:
        assert r.status in (PlanStatus.NO_PATH, PlanStatus.ITERATION_LIMIT), r.status
        assert r.poses is None and len(r.path) == 0
        return
    kin = KINEMATICS[steering]
    check_car_path(occ, r, Footprint.parse(fp), radius, s,
                   (g[0], g[1], None if goal_free else g[2]), kin)
    assert r.stats["kinematics"] == kin and r.options["steering"] == steering
    assert r.cost == pytest.approx(r.stats["arc_length"], rel=1e-12)
    assert math.hypot(*(r.poses[-1, :2] - g[:2])) < 1e-9          # exactly the goal
    if not goal_free:
        assert abs(se2.wrap(float(r.poses[-1, 2]) - g[2])) < 1e-9


def _maze():
    occ = np.zeros((30, 40), bool)
    occ[:22, 13:16] = True
    occ[8:, 26:29] = True
    return GridMap.from_occupancy(occ)


@pytest.mark.parametrize("name", PLANNERS)
@pytest.mark.parametrize("steering", ["dubins", "reeds-shepp"])
def test_seeded_runs_repeat_and_other_seeds_differ(name, steering):
    runs = []
    for seed in (3, 3, 4):
        r = plan(_maze(), (4, 25), (36, 4), name, steering=steering, min_turn_radius=2.5,
                 footprint="rect:2,1", start_heading=0.0, goal_heading=0.0, seed=seed,
                 **({"nodes": 300} if name == "prm" else {"iterations": 1500}))
        assert r.found, (name, steering, seed, r.status)
        runs.append((r.poses.tolist(), r.directions.tolist(), r.cost, r.stats["samples"],
                     r.stats["collision_checks"], r.generated))
    assert runs[0] == runs[1]
    assert runs[0] != runs[2]


@pytest.mark.parametrize("name", ["rrt-star", "informed-rrt-star"])
@pytest.mark.parametrize("steering", ["dubins", "reeds-shepp"])
def test_the_anytime_cost_never_increases(name, steering):
    r = plan(_maze(), (4, 25), (36, 4), name, steering=steering, min_turn_radius=2.5,
             start_heading=0.0, goal_heading=0.0, seed=1, iterations=2500)
    hist = r.stats["cost_history"]
    assert r.found and len(hist) >= 2
    costs = [c for _t, _i, c in hist]
    assert all(b < a for a, b in itertools.pairwise(costs))
    assert [i for _t, i, _c in hist] == sorted(i for _t, i, _c in hist)
    assert r.cost == pytest.approx(costs[-1], rel=1e-9)
    assert r.stats["time_to_first_ms"] == hist[0][0]
    # the first path (rrt, same seed) is never better than RRT*'s last
    first = plan(_maze(), (4, 25), (36, 4), "rrt", steering=steering, min_turn_radius=2.5,
                 start_heading=0.0, goal_heading=0.0, seed=1)
    assert first.found and r.cost <= costs[0] + 1e-9


def test_without_obstacles_rrt_star_converges_to_the_reeds_shepp_curve():
    grid = GridMap.from_occupancy(np.zeros((40, 60), bool))
    s, g = (8, 20, 0.0), (50, 22, 0.0)          # a lane change: never the first path
    want = reeds_shepp_length((s[0], -s[1], s[2]), (g[0], -g[1], g[2]), 4.0)
    costs = []
    for it in (300, 3000):
        r = plan(grid, s[:2], g[:2], "rrt-star", steering="reeds-shepp", min_turn_radius=4.0,
                 start_heading=s[2], goal_heading=g[2], seed=0, iterations=it)
        assert r.found and r.cost >= want - 1e-9
        costs.append(r.cost)
    assert costs[1] <= costs[0] and costs[1] <= 1.01 * want       # measured 0.75% above
    for seed in (1, 2):                                            # and not by one seed
        r = plan(grid, s[:2], g[:2], "informed-rrt-star", steering="reeds-shepp",
                 min_turn_radius=4.0, start_heading=s[2], goal_heading=g[2], seed=seed,
                 iterations=3000)
        assert want - 1e-9 <= r.cost <= 1.05 * want


def test_free_space_dubins_is_the_dubins_curve_and_forward():
    grid = GridMap.from_occupancy(np.zeros((40, 60), bool))
    s, g = (30, 20, 0.0), (26, 20, math.pi / 2)                  # behind: a loop forward
    want = dubins_length((s[0], -s[1], s[2]), (g[0], -g[1], g[2]), 4.0)
    for name in PLANNERS:
        r = plan(grid, s[:2], g[:2], name, steering="dubins", min_turn_radius=4.0,
                 start_heading=s[2], goal_heading=g[2], seed=0,
                 **({} if name == "prm" else {"iterations": 500}))
        assert r.found and (r.directions == 1).all() and not r.cusps, name
        assert want - 1e-9 <= r.cost <= 1.25 * want, (name, r.cost, want)


def test_reeds_shepp_reverses_where_it_must():
    # a dead end two car widths wide: the car drives in facing the wall and must back out
    occ = np.ones((14, 30), bool)
    occ[5:9, 1:29] = False
    grid = GridMap.from_occupancy(occ)
    for name in ("rrt-star", "prm"):
        r = plan(grid, (24, 7), (6, 7), name, steering="reeds-shepp", min_turn_radius=3.0,
                 footprint="rect:2,1", start_heading=0.0, goal_heading=0.0, seed=2,
                 **({"nodes": 400} if name == "prm" else {"iterations": 1500}))
        assert r.found, name
        check_car_path(occ, r, Footprint.parse("rect:2,1"), 3.0, (24, 7, 0.0), (6, 7, 0.0))
        assert (r.directions == -1).any()
        fwd = plan(grid, (24, 7), (6, 7), name, steering="dubins", min_turn_radius=3.0,
                   footprint="rect:2,1", start_heading=0.0, goal_heading=0.0, seed=2,
                   **({"nodes": 200, "iterations": 400} if name == "prm"
                      else {"iterations": 400}))
        assert not fwd.found            # forward only: no room to turn round


def test_a_free_goal_heading_takes_any_and_the_trivial_query():
    grid = GridMap.from_occupancy(np.zeros((20, 30), bool))
    for name in PLANNERS:
        r = plan(grid, (3, 10), (26, 4), name, steering="reeds-shepp", min_turn_radius=3.0,
                 seed=1, **_budget(name))
        assert r.found and r.options["goal_heading"] is None, name
        assert r.poses[-1, :2].tolist() == [26.0, 4.0]
        same = plan(grid, (3, 10), (3, 10), name, steering="dubins", start_heading=0.5)
        assert same.found and same.poses.tolist() == [[3.0, 10.0, 0.5]], name
        assert same.cost == 0.0


def test_no_path_is_a_proof_and_the_prm_roadmap_is_kept():
    occ = np.zeros((9, 15), bool)
    occ[:, 7] = True
    for name in PLANNERS:
        r = plan(GridMap.from_occupancy(occ), (1, 4), (13, 4), name, steering="dubins",
                 min_turn_radius=2.0)
        assert r.status is PlanStatus.NO_PATH and r.poses is None, name
    grid = _maze()
    a = plan(grid, (4, 25), (36, 4), "prm", steering="reeds-shepp", min_turn_radius=2.5)
    b = plan(grid, (36, 25), (4, 4), "prm", steering="reeds-shepp", min_turn_radius=2.5)
    assert a.found and b.found
    assert any("roadmap built" in n for n in a.notes)
    assert any("roadmap reused" in n for n in b.notes)
    assert b.stats["roadmap_nodes"] >= a.stats["roadmap_nodes"]


def test_budgets_stop_the_planners():
    grid = _maze()
    for name in ("rrt-star", "informed-rrt-star"):
        r = plan(grid, (4, 25), (36, 4), name, steering="dubins", min_turn_radius=2.5,
                 iterations=5)
        assert r.status is PlanStatus.ITERATION_LIMIT and r.stats["iterations"] == 5
    from navlab import Budget

    r = plan(grid, (4, 25), (36, 4), "rrt-star", steering="reeds-shepp",
             min_turn_radius=2.5, budget=Budget(time_limit=0.2))
    assert r.found and r.stats["iterations"] > 100       # anytime: until the time is up


def test_bad_steering_and_options_are_one_line():
    grid = GridMap.from_occupancy(np.zeros((10, 12), bool))
    for name in PLANNERS:
        with pytest.raises(InvalidOption, match=r"^unknown steering 'bicycle'; choose one of "
                                                r"straight, dubins, reeds-shepp$"):
            plan(grid, (1, 1), (10, 8), name, steering="bicycle")
        with pytest.raises(InvalidOption, match=r"^min_turn_radius must be a number > 0"):
            plan(grid, (1, 1), (10, 8), name, steering="dubins", min_turn_radius=0)
        with pytest.raises(InvalidOption, match=r"^check_step must be a number"):
            plan(grid, (1, 1), (10, 8), name, steering="reeds-shepp", check_step=2)
    with pytest.raises(InvalidOption, match=r"^rrt-connect plans with steering 'straight' "
                                            r"only .*[^\n]$"):
        plan(grid, (1, 1), (10, 8), "rrt-connect", steering="dubins")
    # straight steering: the 2D planner, the pose options noted as ignored
    r = plan(grid, (1, 1), (10, 8), "rrt", footprint="disc:1", seed=1)
    assert r.found and r.poses is None
    assert any("plans a point: footprint ignored" in n for n in r.notes)
    assert "start_pose" not in r.options


def test_the_compiled_curves_are_the_library_curves():
    rng = np.random.default_rng(7)
    out = np.zeros((5, 2))
    for _ in range(400):
        a = tuple(rng.uniform([-20, -20, -4], [20, 20, 4]).tolist())
        b = tuple(rng.uniform([-20, -20, -4], [20, 20, 4]).tolist())
        radius = float(rng.uniform(0.5, 6))
        for mode, curve, length in ((se2.RS, reeds_shepp, reeds_shepp_length),
                                    (se2.DUBINS, dubins, dubins_length)):
            m, total = se2._curve(mode, *a, *b, radius, out)
            want = length(a, b, radius)
            assert total == pytest.approx(want, rel=1e-9, abs=1e-9)
            assert se2._curve_len(mode, *a, *b, radius) == pytest.approx(want, rel=1e-12,
                                                                          abs=1e-12)
            assert sum(abs(s) for _k, s in out[:m]) == pytest.approx(want, abs=1e-8)
            assert curve(a, b, radius).length == pytest.approx(want, rel=1e-9, abs=1e-9)
            # the motions end at b
            end = se2.motion_poses(a, [tuple(v) for v in out[:m]], 0.5, 0.0)
            end = end[-1] if len(end) else np.array(a)
            assert math.hypot(end[0] - b[0], end[1] - b[1]) < 1e-7
            assert abs(se2.wrap(float(end[2]) - b[2])) < 1e-7
            if mode == se2.DUBINS:
                assert (out[:m, 1] > 0).all()


def test_the_lower_bounds_never_exceed_the_curves():
    rng = np.random.default_rng(11)
    for scale in (0.2, 1.0, 5.0, 30.0):
        for _ in range(1500):
            a = rng.normal(0, scale, 3)
            b = rng.normal(0, scale, 3)
            a[2], b[2] = rng.uniform(-math.pi, math.pi, 2)
            if rng.random() < 0.3:
                b[2] = a[2] + rng.normal(0, 0.1)
            radius = float(rng.uniform(0.5, 5))
            d = b - a
            args = (d[0], d[1], d[2], math.cos(a[2]), math.sin(a[2]), math.cos(b[2]),
                    math.sin(b[2]), radius)
            rs = reeds_shepp_length(tuple(a), tuple(b), radius)
            db = dubins_length(tuple(a), tuple(b), radius)
            assert se2._lower_bound(*args, False) <= rs + 1e-9
            assert se2._lower_bound(*args, True) <= db + 1e-9


def test_the_nearest_neighbours_are_exact():
    grid = GridMap.from_occupancy(np.zeros((30, 40), bool))
    q = se2._query(Problem(grid, (1, 1), (30, 20)), "dubins", None, 3.0, 0.0, 0.0, None,
                   None, None)
    rng = np.random.default_rng(3)
    for mode in (se2.RS, se2.DUBINS):
        tree = se2._Tree(q)
        n = 700
        pts = np.column_stack([rng.uniform(-0.5, 39.5, n), -rng.uniform(-0.5, 29.5, n),
                               rng.uniform(-math.pi, math.pi, n)])
        for i, p in enumerate(pts):
            se2._add(i, *p, -1, 0.0, np.zeros((0, 2)), 0, tree.P, tree.cost, tree.par,
                     tree.M, tree.mc, tree.fch, tree.nsb, tree.head, tree.nxt, tree.bsize,
                     tree.nbx, tree.nby)
        idx, lens = np.zeros(20, np.int64), np.zeros(20)
        for _ in range(30):
            x, y, t = rng.uniform(-0.5, 39.5), -rng.uniform(-0.5, 29.5), rng.uniform(-3, 3)
            for to_q in (True, False):
                cnt, evals = se2._knn(tree.P, tree.head, tree.nxt, tree.bsize, tree.nbx,
                                      tree.nby, x, y, t, 3.0, mode, to_q, 20, math.inf, -1,
                                      idx, lens)
                f = reeds_shepp_length if mode == se2.RS else dubins_length
                ref = sorted(f(tuple(p), (x, y, t), 3.0) if to_q else f((x, y, t), tuple(p), 3.0)
                             for p in pts)[:20]
                assert cnt == 20 and evals < n
                np.testing.assert_allclose(lens, ref, rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize("name", PLANNERS)
def test_the_cli_json_of_a_steered_plan_is_valid(capsys, tmp_path, name):
    from tests.cli.test_json_schemas import check, output

    m = tmp_path / "room.map"
    rows = ["." * 30] * 20
    rows[8:12] = ["." * 12 + "@" * 6 + "." * 12] * 4
    m.write_text("type octile\nheight 20\nwidth 30\nmap\n" + "\n".join(rows) + "\n")
    opts = ["-o", "steering=reeds-shepp", "-o", "min_turn_radius=3", "-o",
            "footprint=rect:2,1", "-o", "goal_heading=0"]
    budget = ["--iterations", "600"] if name != "prm" else []
    d = check("plan", output(capsys, "plan", m, "-s", "2,10", "-g", "27,10", "-a", name,
                             *opts, *budget, "--seed", "1", "--json"))
    assert d["found"] and len(d["poses"]) == len(d["path"]) == len(d["directions"])
    assert d["kinematics"] == "car" and d["options"]["steering"] == "reeds-shepp"
    assert d["poses"][-1] == [27.0, 10.0, 0.0]


def test_cell_costs_are_integrated_along_the_poses():
    rng = np.random.default_rng(2)
    grid = GridMap.from_occupancy(np.zeros((20, 30), bool), cost=1.0 + 2.0 * rng.random((20, 30)))
    r = plan(grid, (2, 10), (27, 10), "rrt-star", steering="dubins", min_turn_radius=3.0,
             goal_heading=0.0, iterations=300)
    assert r.found and r.cost >= r.length - 1e-9
    assert r.cost != pytest.approx(r.stats["arc_length"])
    assert any("cell costs are not in its search" in n for n in r.notes)
