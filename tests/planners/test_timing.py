"""Honest timings (issue 25, item 4): ``time_ms`` is the work, one-time work is ``setup_ms``.

No absolute wall time is asserted (the machine is shared): only the split. A fresh
process with an empty numba cache compiles every kernel it uses; its ``time_ms`` must
still be the search's alone, the compilation reported apart (``compiled``,
``setup_ms``). In one process the second identical call pays nothing once.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import threading

import numpy as np
import pytest

from navlab.core.grid import GridMap
from navlab.core.jit import njit
from navlab.planners.api import compare, plan
from navlab.planners.timing import Stopwatch, ensure, one_time, warmed, work_clock

#: One planner per family that the issue names, and a few more.
FAMILIES = ("rrt", "prm", "theta-star", "astar", "jps", "dijkstra", "bidirectional",
            "rrt-star", "lazy-theta-star", "visibility-graph", "voronoi", "potential-field",
            "navigation-function", "bfs")

MAP = "..........\n" * 3 + "....#.....\n" * 4 + "..........\n" * 3


@pytest.fixture(scope="module")
def cold_env(tmp_path_factory):
    """The environment of a process whose numba cache starts empty (one for this module)."""
    env = dict(os.environ)
    env["NUMBA_CACHE_DIR"] = str(tmp_path_factory.mktemp("numba-cache"))
    env.pop("NUMBA_DISABLE_JIT", None)
    return env


@pytest.fixture(scope="module")
def map_file(tmp_path_factory):
    p = tmp_path_factory.mktemp("maps") / "room10.txt"
    p.write_text(MAP)
    return p


def _plan_json(env, map_file, algorithm):
    r = subprocess.run([sys.executable, "-m", "navlab", "plan", str(map_file), "--start", "0,5",
                        "--goal", "9,5", "-a", algorithm, "--json"], env=env,
                       capture_output=True, text=True, timeout=600, check=False)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


@pytest.mark.parametrize("algorithm", ["rrt", "prm", "theta-star", "astar", "jps"])
def test_first_cli_call_with_an_empty_cache_reports_the_compilation_apart(
        cold_env, map_file, algorithm):
    d = _plan_json(cold_env, map_file, algorithm)
    assert d["found"]
    assert d["compiled"] is True
    assert d["setup_ms"] > 0
    # the split: the search on a 10x10 map is a small fraction of the one-time work
    assert d["time_ms"] < d["setup_ms"]
    assert d["time_ms"] < 0.25 * d["setup_ms"]


def test_a_later_cli_call_loads_the_kernels_and_reports_the_load_apart(cold_env, map_file):
    """The issue's 840-1130 ms: rrt's time_ms on a warm cache was its first-call set-up."""
    _plan_json(cold_env, map_file, "rrt")  # the cache holds rrt's kernels now
    d = _plan_json(cold_env, map_file, "rrt")
    assert d["compiled"] is True  # loaded from the disk cache: still one-time work
    assert d["time_ms"] < d["setup_ms"]


@pytest.fixture(scope="module")
def grid():
    occ = np.zeros((10, 10), dtype=bool)
    occ[3:7, 4] = True
    return GridMap.from_occupancy(occ)


#: The planners that navlab.plan answers through a compiled driver from the second query
#: on a map (navlab.planners.bound): that query loads the driver's entry.
ENGINES = ("astar", "jps", "dijkstra")


@pytest.mark.parametrize("algorithm", FAMILIES)
def test_second_identical_call_pays_no_one_time_work(grid, algorithm):
    first = plan(grid, (0, 5), (9, 5), algorithm)
    second = plan(grid, (0, 5), (9, 5), algorithm)
    assert first.status == second.status  # (potential-field stalls here: still an answer)
    assert first.setup_ms >= 0.0 and second.time_ms >= 0.0
    if algorithm in ENGINES:  # the driver's first query: its entry loaded (once), timed apart
        assert second.compiled is (second.setup_ms > 0)
        second = plan(grid, (0, 5), (9, 5), algorithm)
    assert second.compiled is False
    assert second.setup_ms == 0.0
    d = second.to_dict()
    assert d["setup_ms"] == 0.0 and d["compiled"] is False


@pytest.mark.parametrize("algorithm", ["astar", "jps", "dijkstra", "bfs", "theta-star", "rrt"])
def test_the_planners_own_function_pays_nothing_on_its_second_call(grid, algorithm):
    from navlab.planners.api import plan_unbound

    plan_unbound(grid, (0, 5), (9, 5), algorithm)
    r = plan_unbound(grid, (0, 5), (9, 5), algorithm)
    assert r.compiled is False and r.setup_ms == 0.0


@pytest.mark.parametrize("algorithm", ["astar", "jps", "dijkstra"])
def test_a_new_map_pays_its_tables_as_setup_not_as_search_time(algorithm):
    occ = np.zeros((40, 60), dtype=bool)
    occ[5:35, 30] = True
    g = GridMap.from_occupancy(occ)
    plan(GridMap.from_occupancy(np.zeros((3, 3), bool)), (0, 0), (2, 2), algorithm)  # warm
    r = plan(g, (0, 20), (59, 20), algorithm)
    assert r.setup_ms > 0  # the search graph (and JPS's jump table) of the new map
    again = plan(g, (0, 20), (59, 20), algorithm)
    assert again.setup_ms == 0.0


def test_compare_results_carry_the_split(grid):
    for r in compare(grid, (0, 5), (9, 5), ["astar", "rrt", "theta-star"]):
        assert r.setup_ms >= 0.0 and isinstance(r.compiled, bool)
        assert {"setup_ms", "compiled"} <= set(r.to_dict())


def test_a_kernel_compiled_inside_the_timed_work_is_left_out_of_it():
    @njit(cache=False)
    def fresh(a):  # new: compiled on its first call, in the middle of the "search"
        s = 0.0
        for v in a:
            s += v * v
        return s

    w = Stopwatch()
    fresh(np.arange(10.0))
    assert w.compiled()
    assert w.setup_ms() > 0
    assert w.elapsed_ms() < w.setup_ms()
    w2 = Stopwatch()
    fresh(np.arange(10.0))
    assert not w2.compiled() and w2.setup_ms() == 0.0


def test_one_time_blocks_nest_and_stop_the_work_clock():
    w = Stopwatch()
    c0 = work_clock()
    with one_time():
        inner = work_clock()
        with one_time():
            sum(range(20000))
        assert work_clock() == inner  # stands still inside
    assert work_clock() >= c0
    assert w.setup_ms() > 0 and not w.compiled()


def test_ensure_runs_a_warm_up_once_and_a_recursive_call_goes_on():
    calls = []

    def warm():
        calls.append(1)
        assert ensure("test-set", warm) == 0.0  # the warm-up calling its planner back

    assert ensure("test-set", warm) > 0.0
    assert ensure("test-set", warm) == 0.0
    assert calls == [1]
    assert "test-set" in warmed()


def test_a_failed_warm_up_can_be_tried_again():
    def boom():
        raise RuntimeError("no")

    with pytest.raises(RuntimeError):
        ensure("test-boom", boom)
    assert ensure("test-boom", lambda: None) > 0.0


def test_the_accounts_are_per_thread():
    w = Stopwatch()
    t = threading.Thread(target=lambda: one_time().__enter__() or sum(range(10000)))
    t.start()
    t.join()  # another thread's one-time work (left open there) is not this one's
    assert w.setup_ms() == 0.0 and not w.compiled()


def test_replanner_first_answer_reports_its_warm_up():
    from navlab.planners.incremental import make_replanner

    g = GridMap.from_occupancy(np.zeros((5, 7), bool))
    rp = make_replanner("lpastar", g, (0, 2), (6, 2))
    r1 = rp.replan()
    r2 = rp.replan()
    assert r1.setup_ms >= 0.0
    assert r2.setup_ms == 0.0 and r2.compiled is False


SCENARIO = """
name: tiny
map: {room: [3.0, 2.0], resolution: 0.1}
world:
  add:
    - box: [1.4, 0.2, 1.6, 0.8]
robot: {kind: diff-drive, radius: 0.15, max_speed: 0.5, max_omega: 1.5}
start: [0.4, 1.0]
goal: [2.6, 1.0]
sensor: {beams: 90, fov_deg: 360, max_range: 2.0, noise_std: 0.01}
planner: {name: astar, margin: 0.05}
controller: {name: dwa}
sim: {dt: 0.1, time_limit: 3.0}
"""


def test_simulate_with_an_empty_cache_keeps_compilation_out_of_step_and_plan_times(
        cold_env, tmp_path):
    scen = tmp_path / "tiny.yaml"
    scen.write_text(SCENARIO)
    r = subprocess.run([sys.executable, "-m", "navlab", "simulate", str(scen), "--json"],
                       env=cold_env, capture_output=True, text=True, timeout=900, check=False)
    assert r.returncode in (0, 1), r.stderr
    d = json.loads(r.stdout)
    assert d["compiled"] is True
    assert d["setup_ms"] > 0
    # every controller step and every plan is a small share of the one-time work
    assert d["compute_ms_max"] < 0.1 * d["setup_ms"]
    assert d["plan_setup_ms"] > 0
    # (the planner's compilation is in setup_ms, seconds on an empty cache: all of the
    # run's plans together are a small share of it, on a machine of any speed)
    assert d["plan_ms_total"] < 0.1 * d["setup_ms"]


def test_simulate_in_process_second_run_pays_nothing_once():
    from navlab.sim.navigator import simulate
    from navlab.sim.scenario import parse_scenario

    scen = parse_scenario(SCENARIO)
    a = simulate(scen, seed=0)
    b = simulate(scen, seed=0)
    assert a.setup_ms >= 0.0
    assert b.to_dict()["plan_setup_ms"] == 0.0
    assert b.control_setup_ms == 0.0
    # the same run: the same steps, whatever the one-time work of the first
    assert a.steps == b.steps and a.reason == b.reason
