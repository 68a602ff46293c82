#!/usr/bin/env python3
"""navlab's grid search against the libraries people would use instead, in one run.

Run it with ``bash benchmarks/run.sh`` (which installs the peers into their own
environment, benchmarks/.venv) or, where the peers are installed, ``python
benchmarks/bench_speed.py [--quick]``. It prints tables, and writes JSON and plots to
``--out`` (default benchmarks/results/).

Every library is timed on the same maps and queries, in this process, after the same
warm-up; semantics are normalised before anything is compared:

* problem "octile" (MovingAI's): 8-connected, straight 1, diagonal sqrt 2, no corner
  cutting, cost = path length. navlab A*/JPS/Dijkstra; tcod's Pathfinder on a
  CustomGraph whose diagonal edges carry a "both orthogonal neighbours free" condition
  (integer costs 100000 / 141421, i.e. sqrt 2 to 2.5e-6); networkx ``astar_path`` on a
  graph of the legal moves (graph build timed apart); python-pathfinding with
  ``DiagonalMovement.only_when_no_obstacle`` (pure Python: capped in time, see notes).
* problem "pyastar2d" (pyastar2d's own): every move costs 1, diagonals may cut
  corners, Chebyshev heuristic. navlab A* (tie-breaking toward larger g, its default
  on such grids) against pyastar2d.
* Dijkstra distance field over the whole map: navlab ``distance_field`` against
  ``scipy.sparse.csgraph.dijkstra`` on a prebuilt graph, and with the graph build.

Every returned path is checked (legal moves, free cells) and costed with
``navlab.path.check_path``; every optimal planner must return the same cost as navlab
A*, and a mismatch is printed, never hidden. Medians of per-query wall time are
reported, with each peer's ratio to navlab A* measured in the same run; the timed
queries go round the libraries one query at a time, so that a noisy moment on a
shared machine falls on all of them alike. Only the
library's own call is timed (turning its answer into cells for the check is not), and
a query that takes under 5 ms is run up to 15 times and its median kept: the same
rule for every library.
"""

from __future__ import annotations

import argparse
import datetime
import json
import math
import os
import platform
import subprocess
import sys
import tempfile
import time
import tracemalloc
from pathlib import Path

import numpy as np
import scipy.sparse
import scipy.sparse.csgraph

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from maps import far_queries, maze_map, random_map, rooms_map  # noqa: E402

import navlab  # noqa: E402
from navlab import GridMap, MoveModel  # noqa: E402
from navlab.path import check_path  # noqa: E402
from navlab.planners.graph.jps import jump_table  # noqa: E402
from navlab.planners.graph.space import grid_graph  # noqa: E402

SQRT2 = math.sqrt(2.0)
#: queries faster than this (seconds, summed over runs) are run again, up to
#: SHORT_REPEATS times, and their median time is kept
SHORT_S = 0.005
SHORT_REPEATS = 15
OCTILE = MoveModel()
PYASTAR = MoveModel(diagonal_cost=1.0, corner_cutting=True)


# ----------------------------------------------------------------------------- memory
def _rss_reset() -> int:
    """Reset the peak-RSS mark (Linux) and return the current RSS in bytes."""
    try:
        Path("/proc/self/clear_refs").write_text("5")
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) * 1024
    except OSError:
        pass
    return -1


def _rss_peak() -> int:
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) * 1024
    except OSError:
        pass
    return -1


# ------------------------------------------------------------------------------ peers
def legal_edges(occ: np.ndarray, corner_cutting: bool):
    """(src, dst, is_diagonal) arrays of the legal moves, node id = row * W + col."""
    h, w = occ.shape
    free = np.zeros((h + 2, w + 2), bool)
    free[1:-1, 1:-1] = ~occ
    src, dst, diag = [], [], []
    ids = np.arange(h * w).reshape(h, w)
    for dr in (-1, 0, 1):
        for dc in (-1, 0, 1):
            if dr == dc == 0:
                continue
            ok = free[1:-1, 1:-1] & free[1 + dr : h + 1 + dr, 1 + dc : w + 1 + dc]
            if dr and dc and not corner_cutting:
                ok &= free[1 + dr : h + 1 + dr, 1:-1] & free[1:-1, 1 + dc : w + 1 + dc]
            r, c = np.nonzero(ok)
            src.append(ids[r, c])
            dst.append(ids[r + dr, c + dc])
            diag.append(np.full(len(r), bool(dr and dc)))
    return np.concatenate(src), np.concatenate(dst), np.concatenate(diag)


class Peer:
    name = ""
    problem = "octile"
    optimal = True
    note = ""
    time_cap_s = 1e9
    build_s = 0.0

    def setup(self, occ: np.ndarray) -> None:
        """Build whatever the library needs for this map (timed apart)."""

    def solve(self, start, goal):
        """The library's own call (timed): its native answer."""
        raise NotImplementedError

    def cells(self, answer):  # -> list of (x, y) or None
        """The answer as cells (x, y), for checking (not timed)."""
        return answer

    def query(self, start, goal):
        return self.cells(self.solve(start, goal))

    expanded = None  # set by navlab peers


class NavlabPeer(Peer):
    def __init__(self, algorithm: str, problem: str = "octile", **options):
        self.algorithm = algorithm
        self.problem = problem
        self.options = options
        suffix = "".join(f" {k}={v}" for k, v in options.items() if k != "heuristic")
        self.name = f"navlab {algorithm}{suffix}"
        self.optimal = True

    def setup(self, occ):
        t = time.perf_counter()
        self.grid = GridMap.from_occupancy(occ)
        model = OCTILE if self.problem == "octile" else PYASTAR
        self.kw = dict(connectivity=8, diagonal_cost=model.diagonal_cost,
                       corner_cutting=model.corner_cutting, **self.options)
        graph = grid_graph(self.grid, model)  # the per-map structure, built once
        if self.algorithm == "jps":
            jump_table(graph)  # JPS's jump distances, also once per map
        self.build_s = time.perf_counter() - t

    def solve(self, start, goal):
        return navlab.plan(self.grid, start, goal, algorithm=self.algorithm, **self.kw)

    def cells(self, r):
        self.expanded = r.expanded
        return r.path.tolist() if r.found else None


class TcodPeer(Peer):
    name = "tcod Pathfinder"
    note = "integer costs 100000/141421; diagonal edges conditioned on both orthogonals free"

    def setup(self, occ):
        import tcod.path

        t = time.perf_counter()
        h, w = occ.shape
        cost = (~occ).astype(np.int32)
        free = np.zeros((h + 2, w + 2), bool)
        free[1:-1, 1:-1] = ~occ
        g = tcod.path.CustomGraph((h, w))
        g.add_edges(edge_map=[[0, 100000, 0], [100000, 0, 100000], [0, 100000, 0]], cost=cost)
        for dr in (-1, 1):
            for dc in (-1, 1):
                cond = (free[1 + dr : h + 1 + dr, 1:-1] & free[1:-1, 1 + dc : w + 1 + dc])
                g.add_edge((dr, dc), 141421, cost=cost, condition=cond.astype(np.int8))
        g.set_heuristic(cardinal=100000, diagonal=141421)
        self.graph = g
        self.tcod = tcod.path
        self.build_s = time.perf_counter() - t

    def solve(self, start, goal):
        pf = self.tcod.Pathfinder(self.graph)
        pf.add_root((start[1], start[0]))
        self.goal = goal
        return pf.path_to((goal[1], goal[0]))

    def cells(self, p):
        if len(p) == 0 or tuple(p[-1]) != (self.goal[1], self.goal[0]):
            return None
        return [(int(c), int(r)) for r, c in p]


class NetworkxPeer(Peer):
    name = "networkx astar_path"
    note = "graph of legal moves built once per map (build time apart); pure Python search"
    time_cap_s = 20.0

    def setup(self, occ):
        import networkx as nx

        t = time.perf_counter()
        h, w = occ.shape
        s, d, diag = legal_edges(occ, corner_cutting=False)
        a = scipy.sparse.csr_matrix((np.where(diag, SQRT2, 1.0), (s, d)), shape=(h * w, h * w))
        self.G = nx.from_scipy_sparse_array(a, create_using=nx.DiGraph)
        self.w = w
        self.nx = nx
        self.build_s = time.perf_counter() - t

    def solve(self, start, goal):
        w = self.w

        def octile(u, v):
            dy, dx = abs(u // w - v // w), abs(u % w - v % w)
            return max(dx, dy) + (SQRT2 - 1) * min(dx, dy)

        try:
            return self.nx.astar_path(self.G, start[1] * w + start[0], goal[1] * w + goal[0],
                                      heuristic=octile, weight="weight")
        except self.nx.NetworkXNoPath:
            return None

    def cells(self, p):
        return None if p is None else [(n % self.w, n // self.w) for n in p]


class PathfindingPeer(Peer):
    name = "python-pathfinding"
    note = "pure Python; DiagonalMovement.only_when_no_obstacle"
    time_cap_s = 20.0

    def setup(self, occ):
        from pathfinding.core.diagonal_movement import DiagonalMovement
        from pathfinding.core.grid import Grid
        from pathfinding.finder.a_star import AStarFinder

        t = time.perf_counter()
        self.g = Grid(matrix=(~occ).astype(int).tolist())
        self.finder = AStarFinder(diagonal_movement=DiagonalMovement.only_when_no_obstacle)
        self.build_s = time.perf_counter() - t

    def solve(self, start, goal):
        self.g.cleanup()  # the library needs it between searches: part of a query
        path, _ = self.finder.find_path(self.g.node(*start), self.g.node(*goal), self.g)
        return path

    def cells(self, path):
        if not path:
            return None
        return [(n.x, n.y) if hasattr(n, "x") else tuple(n) for n in path]


class Pyastar2dPeer(Peer):
    name = "pyastar2d"
    problem = "pyastar2d"
    note = "C++; every move costs 1, diagonals may cut corners"

    def setup(self, occ):
        import pyastar2d

        self.weights = np.where(occ, np.inf, 1.0).astype(np.float32)
        self.lib = pyastar2d

    def solve(self, start, goal):
        return self.lib.astar_path(self.weights, (start[1], start[0]), (goal[1], goal[0]),
                                   allow_diagonal=True)

    def cells(self, p):
        return None if p is None else [(int(c), int(r)) for r, c in p]


def available_peers():
    peers, missing = [], []
    for cls, module in ((TcodPeer, "tcod"), (NetworkxPeer, "networkx"),
                        (PathfindingPeer, "pathfinding"), (Pyastar2dPeer, "pyastar2d")):
        try:
            __import__(module)
            peers.append(cls())
        except ImportError:
            missing.append(module)
    return peers, missing


# --------------------------------------------------------------------------- running
def _time_query(peer: Peer, s, g):
    """Median seconds of the library's own call on one query, its path, and any error.

    A short query is repeated (the same rule for every library) and its median
    taken, so that timer noise and one cold cache do not decide a ratio.
    """
    dt: list[float] = []
    t = time.perf_counter()
    try:
        answer = peer.solve(s, g)
        dt.append(time.perf_counter() - t)
        while sum(dt) < SHORT_S and len(dt) < SHORT_REPEATS:
            t = time.perf_counter()
            answer = peer.solve(s, g)
            dt.append(time.perf_counter() - t)
        return float(np.median(dt)), peer.cells(answer), None
    except Exception as e:
        if not dt:
            dt.append(time.perf_counter() - t)
        return float(np.median(dt)), None, f"error {s}->{g}: {type(e).__name__}: " \
            f"{str(e).strip()[:80]}"


def run_map(peers: list[Peer], occ: np.ndarray, queries, grid: GridMap, log=None) -> list:
    """Time several libraries on one map; check and cost every path.

    Each library is set up (and warmed up) in turn, which is when its build time and
    peak memory are measured. The timed queries then go round the libraries, query by
    query, so that a noisy moment on a shared machine falls on all of them alike
    instead of on whichever library happened to be running.
    """
    recs = []
    for peer in peers:
        base = _rss_reset()
        peer.setup(occ)
        try:
            peer.query(*queries[0])  # warm-up (JIT, caches)
        except Exception as e:  # a library that fails on this map is reported, not fatal
            print(f"  {peer.name}: fails on this map ({type(e).__name__}: "
                  f"{str(e).strip()[:80]})")
        peak = _rss_peak() - base if base >= 0 else -1
        recs.append({"times": [], "costs": [], "expanded": [], "problems": [],
                     "spent": 0.0, "peak": peak})
    model = {"octile": OCTILE, "pyastar2d": PYASTAR}
    for s, g in queries:
        for peer, rec in zip(peers, recs, strict=True):
            if rec["spent"] > peer.time_cap_s and len(rec["times"]) >= 3:
                continue  # a slow library: capped in time, fewer queries (reported)
            t0 = time.perf_counter()
            sec, path, err = _time_query(peer, s, g)
            rec["spent"] += time.perf_counter() - t0
            rec["times"].append(sec)
            if err:
                rec["problems"].append(err)
            if path is None:
                rec["costs"].append(math.inf)
                rec["problems"].append(f"no path {s}->{g}")
            else:
                chk = check_path(grid, path, model[peer.problem])
                if not chk.valid or tuple(path[0]) != tuple(s) or tuple(path[-1]) != tuple(g):
                    rec["problems"].append(f"invalid path {s}->{g}: {chk.problems[:1]}")
                rec["costs"].append(chk.cost)
            if peer.expanded is not None:
                rec["expanded"].append(peer.expanded)
    out = []
    for peer, rec in zip(peers, recs, strict=True):
        times, expanded, peak = rec["times"], rec["expanded"], rec["peak"]
        r = {
            "library": peer.name,
            "problem": peer.problem,
            "queries": len(times),
            "median_ms": float(np.median(times) * 1e3),
            "times_ms": [t * 1e3 for t in times],
            "costs": rec["costs"],
            "expanded_median": float(np.median(expanded)) if expanded else None,
            "exp_per_s": (float(np.sum(expanded) / np.sum(times[: len(expanded)]))
                          if expanded else None),
            "build_s": peer.build_s,
            "peak_rss_mb": peak / 2**20 if peak >= 0 else None,
            "problems": rec["problems"],
            "note": peer.note,
        }
        out.append(r)
        if log is not None:
            log(r)
    return out


def run_peer(peer: Peer, occ: np.ndarray, queries, grid: GridMap):
    """One library on one map (see :func:`run_map`)."""
    return run_map([peer], occ, queries, grid)[0]


def navlab_memory(occ: np.ndarray, queries) -> dict:
    """Working bytes per cell, and allocation per repeated query (tracemalloc)."""
    grid = GridMap.from_occupancy(occ)
    navlab.plan(grid, *queries[0])
    graph = grid_graph(grid, OCTILE)
    cells = occ.size
    with graph.workspaces(1) as (ws,):
        per_cell = (graph.mask.nbytes + ws.g.nbytes + ws.parent.nbytes + ws.seen.nbytes
                    + ws.pos.nbytes) / cells
        heap = ws.keys.nbytes + ws.vals.nbytes + ws.sec.nbytes
    tracemalloc.start()
    navlab.plan(grid, *queries[1 % len(queries)])
    tracemalloc.reset_peak()
    for s, g in queries[:5]:
        navlab.plan(grid, s, g)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    navlab.plan(GridMap.from_occupancy(np.zeros((2, 3), bool)), (0, 0), (2, 1), "jps")  # compile
    fresh = grid_graph(GridMap.from_occupancy(occ), OCTILE)
    t = time.perf_counter()
    table = jump_table(fresh)
    table_ms = (time.perf_counter() - t) * 1e3
    return {"state_bytes_per_cell": per_cell, "heap_bytes": heap,
            "query_alloc_peak_bytes": peak, "query_alloc_bytes_per_cell": peak / cells,
            "jps_table_bytes_per_cell": table.nbytes / cells, "jps_table_build_ms": table_ms}


def dijkstra_field(occ: np.ndarray, source) -> dict:
    grid = GridMap.from_occupancy(occ)
    navlab.distance_field(grid, source)  # warm (graph built once per map)
    t_nav = []
    for _ in range(5):
        t = time.perf_counter()
        d_nav = navlab.distance_field(grid, source)
        t_nav.append(time.perf_counter() - t)
    t = time.perf_counter()
    s, d, diag = legal_edges(occ, corner_cutting=False)
    n = occ.size
    a = scipy.sparse.csr_matrix((np.where(diag, SQRT2, 1.0), (s, d)), shape=(n, n))
    build = time.perf_counter() - t
    t_sp = []
    idx = source[1] * occ.shape[1] + source[0]
    for _ in range(3):
        t = time.perf_counter()
        d_sp = scipy.sparse.csgraph.dijkstra(a, directed=True, indices=idx)
        t_sp.append(time.perf_counter() - t)
    d_sp = d_sp.reshape(occ.shape)
    same = bool(np.array_equal(np.isinf(d_nav), np.isinf(d_sp))
                and np.allclose(d_nav[np.isfinite(d_nav)], d_sp[np.isfinite(d_sp)]))
    return {"navlab_ms": float(np.median(t_nav) * 1e3), "scipy_ms": float(np.median(t_sp) * 1e3),
            "scipy_build_ms": build * 1e3, "same_distances": same}


def cold_start(tmp: Path) -> dict:
    small = tmp / "small.map"
    navlab.save_map(GridMap.from_occupancy(random_map(64, 0.2, 1)), small)
    q = far_queries(random_map(64, 0.2, 1), 1, 1)[0]
    cmd = [sys.executable, "-m", "navlab", "plan", str(small), "--start", f"{q[0][0]},{q[0][1]}",
           "--goal", f"{q[1][0]},{q[1][1]}"]
    subprocess.run(cmd, capture_output=True, check=False)  # make sure the cache is warm
    walls = []
    for _ in range(5):
        t = time.perf_counter()
        subprocess.run(cmd, capture_output=True, check=False)
        walls.append(time.perf_counter() - t)
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp / "numba-cold"))
    code = ("import time; t=time.perf_counter(); import navlab, numpy as np; "
            "g=navlab.GridMap.from_occupancy(np.zeros((8,8),bool)); navlab.plan(g,(0,0),(7,7)); "
            "print(time.perf_counter()-t)")
    first = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    return {"plan_wall_warm_cache_s": float(np.median(walls)),
            "first_call_compile_s": float(first.stdout.strip() or "nan")}


def scaling(sides, queries_per_side, peer_cls) -> dict:
    out = {"sides": list(sides), "navlab_ms": [], "peer_ms": [], "peer": peer_cls.name}
    for side in sides:
        occ = random_map(side, 0.2, side)
        qs = far_queries(occ, queries_per_side, side)
        grid = GridMap.from_occupancy(occ)
        nav = run_peer(NavlabPeer("astar"), occ, qs, grid)
        peer = run_peer(peer_cls(), occ, qs, grid)
        out["navlab_ms"].append(nav["median_ms"])
        out["peer_ms"].append(peer["median_ms"])
        print(f"  side {side:5d}: navlab {nav['median_ms']:9.2f} ms  {peer_cls.name} "
              f"{peer['median_ms']:9.2f} ms", flush=True)
    x = np.log(np.array(sides, float))
    out["navlab_exponent"] = float(np.polyfit(x, np.log(out["navlab_ms"]), 1)[0])
    out["peer_exponent"] = float(np.polyfit(x, np.log(out["peer_ms"]), 1)[0])
    return out


# ------------------------------------------------------------------------------ main
def benchmark_maps(quick: bool, shared: Path | None):
    maps = {
        "random512-25%": random_map(512, 0.25, 512),
        "random1024-20%": random_map(1024, 0.20, 1024),
        "rooms1024": rooms_map(1024, 32, 4, seed=7),
        "maze1024": maze_map(1024, 4, seed=3),
    }
    if shared is not None:
        for name in ("orz900d", "64room_005", "den312d", "brc000d"):
            path = shared / f"{name}.map"
            if path.exists():
                maps[name] = navlab.load_map(path).occupancy.copy()
    if quick:
        keep = ["random512-25%", "rooms1024"] + [k for k in maps if k in ("orz900d",)]
        maps = {k: maps[k] for k in keep}
    return maps


def fmt_table(rows, cols):
    widths = [max(len(c), *(len(str(r.get(c, ""))) for r in rows)) for c in cols]
    lines = ["  ".join(c.ljust(w) for c, w in zip(cols, widths, strict=True)),
             "  ".join("-" * w for w in widths)]
    for r in rows:
        lines.append("  ".join(str(r.get(c, "")).ljust(w) for c, w in zip(cols, widths,
                                                                              strict=True)))
    return "\n".join(lines)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="fewer maps and queries")
    ap.add_argument("--queries", type=int, default=20)
    ap.add_argument("--out", type=Path, default=HERE / "results")
    ap.add_argument("--shared", type=Path, default=None,
                    help="MovingAI maps folder (default: ../shared/data/movingai if present)")
    ap.add_argument("--no-scaling", action="store_true")
    args = ap.parse_args()
    shared = args.shared
    if shared is None:
        cand = HERE.parent.parent / "shared" / "data" / "movingai"
        shared = cand if cand.is_dir() else None
    nq = 6 if args.quick else args.queries
    peers, missing = available_peers()
    print(f"navlab {navlab.__version__}, Python {platform.python_version()}, "
          f"{platform.machine()}, {os.cpu_count()} cores, {datetime.date.today()}")
    if missing:
        print(f"peers not installed (run benchmarks/run.sh): {', '.join(missing)}")
    if shared is None:
        print("MovingAI maps not found: pass --shared DIR to include them")
    results = {"date": str(datetime.date.today()), "machine": platform.platform(),
               "cpus": os.cpu_count(), "maps": {}}
    rows = []
    for name, occ in benchmark_maps(args.quick, shared).items():
        grid = GridMap.from_occupancy(occ)
        qs = far_queries(occ, nq, seed=11)
        print(f"\n== {name} ({occ.shape[1]}x{occ.shape[0]}, {occ.mean():.0%} blocked), "
              f"{len(qs)} queries", flush=True)
        libs = [NavlabPeer("astar"), NavlabPeer("jps"), NavlabPeer("dijkstra")]
        libs += [p for p in peers if p.problem == "octile"]
        libs += [NavlabPeer("astar", "pyastar2d", heuristic="chebyshev"),
                 NavlabPeer("astar", "pyastar2d", heuristic="chebyshev", tie_break="none")]
        libs += [p for p in peers if p.problem == "pyastar2d"]
        if args.quick and occ.size > 600_000:
            libs = [p for p in libs if not isinstance(p, (NetworkxPeer, PathfindingPeer))]

        def log(r):
            print(f"  {r['library']:<42} {r['problem']:<9} {r['median_ms']:10.3f} ms "
                  f"({r['queries']} q)" + (f"  PROBLEMS: {r['problems'][:2]}"
                                           if r["problems"] else ""), flush=True)

        res = run_map(libs, occ, qs, grid, log)
        # correctness: every optimal library returns navlab A*'s cost, per problem
        for problem in ("octile", "pyastar2d"):
            ref = next(r for r in res if r["problem"] == problem and r["library"].startswith(
                "navlab astar"))
            for r in res:
                if r["problem"] != problem:
                    continue
                n = r["queries"]
                tol = 1e-5 if r["library"].startswith("tcod") else 1e-9
                bad = [i for i in range(n)
                       if not math.isclose(r["costs"][i], ref["costs"][i], rel_tol=tol)]
                r["cost_mismatches"] = len(bad)
                r["ratio_to_navlab"] = r["median_ms"] / float(np.median(ref["times_ms"][:n]))
                rows.append({
                    "map": name, "problem": problem, "library": r["library"],
                    "queries": n, "median ms": f"{r['median_ms']:.3f}",
                    "x navlab A*": f"{r['ratio_to_navlab']:.2f}",
                    "expanded": ("" if r["expanded_median"] is None
                                 else f"{r['expanded_median']:.0f}"),
                    "Mexp/s": "" if r["exp_per_s"] is None else f"{r['exp_per_s'] / 1e6:.2f}",
                    "build s": f"{r['build_s']:.2f}",
                    "peak MB": "" if r["peak_rss_mb"] is None else f"{r['peak_rss_mb']:.0f}",
                    "same cost": "yes" if not bad else f"NO ({len(bad)})",
                })
        results["maps"][name] = {"shape": list(occ.shape), "queries": qs, "results": res}

    print("\n== per-query time (median) and ratio to navlab A* on the same problem")
    print(fmt_table(rows, ["map", "problem", "library", "queries", "median ms", "x navlab A*",
                           "expanded", "Mexp/s", "build s", "peak MB", "same cost"]))
    for p in peers:
        if p.note:
            print(f"  note: {p.name}: {p.note}" + (
                f"; at most {p.time_cap_s:.0f} s of queries per map" if p.time_cap_s < 1e8 else ""))

    print("\n== targets")
    targets = []

    def ratio(map_name, lib, problem="octile", vs="navlab astar"):
        res = results["maps"].get(map_name, {}).get("results", [])
        a = next((r for r in res if r["library"].startswith(lib) and r["problem"] == problem),
                 None)
        b = next((r for r in res if r["library"] == vs and r["problem"] == problem), None)
        if a is None or b is None:
            return None
        n = min(a["queries"], b["queries"])
        return float(np.median(a["times_ms"][:n]) / np.median(b["times_ms"][:n]))

    big = [m for m in results["maps"] if results["maps"][m]["shape"][0] >= 1024]
    for m in big:
        for lib, need in (("tcod", 3.0), ("python-pathfinding", 40.0), ("networkx", 40.0)):
            r = ratio(m, lib)
            if r is not None:
                targets.append((f"A* octile on {m}: {lib} / navlab >= {need:g}", r, r >= need))
    for m in results["maps"]:
        r = ratio(m, "pyastar2d", "pyastar2d", vs="navlab astar heuristic=chebyshev")
        if r is None:
            r = ratio(m, "pyastar2d", "pyastar2d",
                      vs=next((x["library"] for x in results["maps"][m]["results"]
                               if x["problem"] == "pyastar2d"
                               and x["library"].startswith("navlab astar")), ""))
        if r is not None:
            targets.append((f"pyastar2d's problem on {m}: pyastar2d / navlab >= 1", r, r >= 1.0))
    for m in results["maps"]:
        r = ratio(m, "navlab astar", vs="navlab jps")
        if r is not None:
            need = 5.0 if m in ("rooms1024", "orz900d", "64room_005", "den312d", "brc000d") else 0
            targets.append((f"JPS on {m}: navlab A* / navlab JPS" + (f" >= {need:g}" if need
                                                                      else " (reported)"),
                            r, r >= need))
    field_maps = [m for m in ("random1024-20%", "rooms1024") if m in results["maps"]]
    results["dijkstra_field"] = {}
    for m in field_maps:
        occ = benchmark_maps(False, None)[m]
        src = far_queries(occ, 1, 5)[0][0]
        d = dijkstra_field(occ, src)
        results["dijkstra_field"][m] = d
        targets.append((f"full Dijkstra field on {m}: scipy (prebuilt graph) / navlab >= 1.5",
                        d["scipy_ms"] / d["navlab_ms"], d["scipy_ms"] / d["navlab_ms"] >= 1.5))
        targets.append((f"full Dijkstra field on {m}: scipy incl. graph build / navlab (reported)",
                        (d["scipy_ms"] + d["scipy_build_ms"]) / d["navlab_ms"], True))
        if not d["same_distances"]:
            print(f"  MISMATCH: navlab and scipy distance fields differ on {m}")
    occ = random_map(1024, 0.2, 1024)
    mem = navlab_memory(occ, far_queries(occ, 6, 11))
    results["memory"] = mem
    targets.append(("working state bytes per cell <= 24", mem["state_bytes_per_cell"],
                    mem["state_bytes_per_cell"] <= 24))
    targets.append(("allocation per repeated query, bytes per cell (<< 1: no O(map) allocation)",
                    mem["query_alloc_bytes_per_cell"], mem["query_alloc_bytes_per_cell"] < 0.5))
    targets.append(("JPS jump table (per map, not per query), bytes per cell (reported)",
                    mem["jps_table_bytes_per_cell"], True))
    targets.append(("JPS jump table build on 1024x1024, ms (reported)",
                    mem["jps_table_build_ms"], True))
    with tempfile.TemporaryDirectory() as tmp:
        cold = cold_start(Path(tmp))
    results["cold_start"] = cold
    targets.append(("navlab plan on a small map, warm numba cache: wall seconds <= 1.5",
                    cold["plan_wall_warm_cache_s"], cold["plan_wall_warm_cache_s"] <= 1.5))
    targets.append(("first-ever call (empty numba cache): import + compile seconds (reported)",
                    cold["first_call_compile_s"], True))
    for text, value, ok in targets:
        print(f"  {'met ' if ok else 'MISS'}  {text}: {value:.2f}")
    results["targets"] = [{"target": t, "value": v, "met": ok} for t, v, ok in targets]

    if not args.no_scaling:
        peer_cls = TcodPeer if any(isinstance(p, TcodPeer) for p in peers) else None
        if peer_cls is not None:
            sides = (128, 256, 512, 1024, 2048) if args.quick else (128, 256, 512, 1024, 2048,
                                                                     4096)
            print("\n== scaling: time per query against map side (random 20%)")
            sc = scaling(sides, 3 if args.quick else 5, peer_cls)
            results["scaling"] = sc
            print(f"  fitted exponent (time ~ side^k): navlab k = {sc['navlab_exponent']:.2f}, "
                  f"{sc['peer']} k = {sc['peer_exponent']:.2f}")

    args.out.mkdir(parents=True, exist_ok=True)
    stamp = datetime.date.today().isoformat()
    jpath = args.out / f"speed-{stamp}.json"
    jpath.write_text(json.dumps(results, indent=1, default=str))
    png = plot(results, args.out / f"speed-{stamp}.png")
    print(f"\nwrote {jpath} and {png}")
    return 0


def plot(results, path: Path) -> Path:
    from matplotlib.figure import Figure

    maps = list(results["maps"])
    libs = []
    for m in maps:
        for r in results["maps"][m]["results"]:
            key = (r["library"], r["problem"])
            if key not in libs:
                libs.append(key)
    fig = Figure(figsize=(13, 5.5), layout="constrained")
    ax = fig.add_subplot(1, 2 if "scaling" in results else 1, 1)
    width = 0.8 / max(len(libs), 1)
    for i, (lib, problem) in enumerate(libs):
        vals = []
        for m in maps:
            r = next((r for r in results["maps"][m]["results"]
                      if r["library"] == lib and r["problem"] == problem), None)
            vals.append(r["median_ms"] if r else np.nan)
        ax.bar(np.arange(len(maps)) + i * width, vals, width, label=f"{lib} [{problem}]")
    ax.set_yscale("log")
    ax.set_xticks(np.arange(len(maps)) + 0.4 - width / 2, maps, rotation=20, fontsize=8)
    ax.set_ylabel("median ms per query (log)")
    ax.set_title("per-query time, same maps and queries", pad=70)
    ax.legend(fontsize=6, ncol=3, loc="lower center", bbox_to_anchor=(0.5, 1.07))
    if "scaling" in results:
        sc = results["scaling"]
        ax2 = fig.add_subplot(1, 2, 2)
        ax2.loglog(sc["sides"], sc["navlab_ms"], "o-",
                   label=f"navlab A* (k={sc['navlab_exponent']:.2f})")
        ax2.loglog(sc["sides"], sc["peer_ms"], "s-",
                   label=f"{sc['peer']} (k={sc['peer_exponent']:.2f})")
        from matplotlib.ticker import NullFormatter

        ax2.set_xticks(sc["sides"], [str(v) for v in sc["sides"]])
        ax2.xaxis.set_minor_formatter(NullFormatter())
        ax2.set_xlabel("map side (cells)")
        ax2.set_ylabel("median ms per query")
        ax2.set_title("scaling on random 20% maps, octile")
        ax2.legend(fontsize=8)
    fig.savefig(path, dpi=110)
    return path


if __name__ == "__main__":
    sys.exit(main())
