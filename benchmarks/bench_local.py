"""Control-step time of every local controller, and navlab's DWA against python-motion-planning's.

    python benchmarks/bench_local.py [--repeat N] [--peer-repeat N] [--json FILE]

(``bash benchmarks/run.sh local`` installs python-motion-planning 2.x into
``benchmarks/.venv`` first.)

The scene is real: the built-in ``u-trap`` scenario run with the navigator (DWA + A*)
until the robot is beside the trap, 5 s in, with its 360-beam scan, its known map (the
U learned) and its global path. From that observation every registered controller's
``step`` is timed (median of ``--repeat`` calls, each on a fresh copy of the controller
state so that no cache carries over between calls: the DWA's window is evaluated in
full every time, and its cursor on the global path is rebuilt). Then the DWA's step
inside whole runs: every built-in scenario with DWA + A*, the control periods' times
as the simulator records them (``compute_ms``), pooled.

The peer is the DWA of ``python-motion-planning`` 2.x (PyPI), on the same map (its
``Grid``, with the same obstacles, resolution and ESDF), the same pose, velocity,
limits, path and a window of the same size (20 x 40 velocities, 3 s horizon), timed
the same way in the same process. Both numbers and their ratio are printed.
"""

from __future__ import annotations

import argparse
import copy
import json
import math
import platform
import statistics
import sys
import time

import numpy as np

from navlab.local import registry
from navlab.local.base import Observation
from navlab.sim import load_scenario
from navlab.sim.navigator import simulate


def capture(t_at: float = 5.0) -> tuple[object, Observation]:
    """Run u-trap with the navigator; return the scenario and the DWA's observation at t_at."""
    from navlab.local.dwa.planner import DWA

    scen = load_scenario("u-trap")
    seen: list[Observation] = []
    orig = DWA.step

    def spy(self: DWA, obs: Observation) -> object:
        if abs(obs.t - t_at) < 1e-9 and not seen:
            seen.append(obs)
        return orig(self, obs)

    DWA.step = spy  # type: ignore[method-assign]
    try:
        simulate(scen.with_overrides(time_limit=t_at + 0.2), seed=0)
    finally:
        DWA.step = orig  # type: ignore[method-assign]
    obs = seen[0]
    # the known map is live: freeze a copy of its state at that instant
    return scen, obs


def time_controller(name: str, scen: object, obs: Observation, repeat: int) -> tuple[float, float]:
    params = scen.controller_params if name == scen.controller else None
    ctrl = registry.make(name, scen.robot, params)
    ctrl.reset(scen.goal, obs.state)
    ctrl.step(obs)  # compile / load the kernels
    ts = []
    for _ in range(repeat):
        c = copy.copy(ctrl)
        c.reset(scen.goal, obs.state)
        t0 = time.perf_counter()
        c.step(obs)
        ts.append((time.perf_counter() - t0) * 1e3)
    return statistics.median(ts), min(ts)


def dwa_parts(scen: object, obs: Observation, repeat: int) -> dict[str, float]:
    """Median ms of the DWA step and of its parts on the same inputs as its step.

    Interleaved (step, candidates, obstacles, target, the compiled window call, in
    turn, ``repeat`` rounds) so that a drift of the machine's speed moves them all.
    The step here keeps its cursor on the path (as in a run).
    """
    from navlab.local.dwa import _kernels, critics
    from navlab.local.dwa.window import candidates

    ctrl = registry.make("dwa", scen.robot, scen.controller_params)
    ctrl.reset(scen.goal, obs.state)
    ctrl.step(obs)
    p, st, robot = ctrl.params, obs.state, scen.robot
    cands = candidates(robot, st, obs.dt, p["v_samples"], p["w_samples"])
    ox, oy = ctrl.obstacles(obs)
    tx, ty = ctrl.target(obs)
    want = critics.preferred_speed(robot.max_speed, math.hypot(ctrl.goal[0] - st.x,
                                                               ctrl.goal[1] - st.y),
                                   robot.max_accel)
    args = (cands, robot.holonomic, st.x, st.y, st.theta, p["horizon"], ox, oy,
            ctrl.point_radius(obs), p["clearance_cap"], ctrl.goal[0], ctrl.goal[1],
            p["goal_tolerance"], obs.dt, robot.max_speed, robot.max_accel, robot.max_alpha,
            tx, ty, want, ctrl._weights, robot.max_speed * p["horizon"])
    fns = {"step": lambda: ctrl.step(obs),
           "candidates": lambda: candidates(robot, st, obs.dt, p["v_samples"], p["w_samples"]),
           "obstacles": lambda: ctrl.obstacles(obs),
           "target": lambda: ctrl.target(obs),
           "curves and scores (compiled)": lambda: _kernels.evaluate_scored(*args)}
    ts: dict[str, list[float]] = {k: [] for k in fns}
    for _ in range(repeat):
        for name, fn in fns.items():
            t0 = time.perf_counter()
            fn()
            ts[name].append((time.perf_counter() - t0) * 1e3)
    return {k: statistics.median(v) for k, v in ts.items()}


def in_runs(names: list[str]) -> dict[str, dict[str, float]]:
    """The DWA's control-step time inside whole runs (navlab's own ``compute_ms``).

    Every built-in scenario run to its end with the navigator (DWA + A*); the times of
    all control periods pooled: the cost a robot sees, each step on that moment's
    scan, known map and path (the controller's cursor on the path carries over
    between steps, as it does in a run).
    """
    from navlab.sim import builtin_names

    out = {}
    for name in names:
        ts: list[float] = []
        for scen_name in builtin_names():
            scen = load_scenario(scen_name)
            if scen.planner == "none":
                scen = scen.with_overrides(planner="astar")
            scen = scen.with_overrides(controller=name)
            ts += simulate(scen, seed=0).compute_ms
        out[name] = {"median_ms": statistics.median(ts),
                     "p90_ms": float(np.percentile(ts, 90)), "steps": len(ts)}
    return out


def dwa_candidates(scen: object, obs: Observation) -> int:
    ctrl = registry.make("dwa", scen.robot)
    ctrl.reset(scen.goal, obs.state)
    return len(ctrl.evaluate(obs)["candidates"])


def peer_dwa(scen: object, obs: Observation, repeat: int) -> tuple[float, float, int] | None:
    try:
        from gymnasium import spaces
        from python_motion_planning.common.env.map.grid import Grid
        from python_motion_planning.common.env.robot.diff_drive_robot import DiffDriveRobot
        from python_motion_planning.common.env.types import TYPES
        from python_motion_planning.controller.path_tracker.dwa import DWA as PeerDWA
    except ImportError as e:
        print(f"python-motion-planning 2.x is not installed ({e}); "
              "run: bash benchmarks/run.sh local", file=sys.stderr)
        return None
    robot = scen.robot
    known = obs.known
    f = known.frame
    occ = known.grid.occupancy
    h, w = occ.shape
    type_map = np.where(occ[::-1, :].T, TYPES.OBSTACLE, TYPES.FREE).astype(np.int8)  # [x, y]
    grid = Grid(bounds=[[f.ox, f.ox + w * f.res], [f.oy, f.oy + h * f.res]],
                resolution=f.res, type_map=type_map)
    grid.update_esdf()
    dt = obs.dt
    acc = np.array([robot.max_accel, 0.0, robot.max_alpha])
    bot = DiffDriveRobot(radius=robot.radius, max_lin_speed=robot.max_speed,
                         max_ang_speed=robot.max_omega, action_min=-acc, action_max=acc)
    st = obs.state
    # a window of the same size: 20 speeds x 40 turn rates over +-a dt
    reso = np.array([2 * robot.max_accel * dt / 18.9999, 1.0, 2 * robot.max_alpha * dt / 38.9999])
    path = [tuple(p) for p in np.asarray(obs.path)]
    ctrl = PeerDWA(
        observation_space=spaces.Box(-np.inf, np.inf, shape=(6,)),
        action_space=spaces.Box(-acc, acc), dt=dt, path=path,
        max_lin_speed=robot.max_speed, max_ang_speed=robot.max_omega,
        robot_model=bot, obstacle_grid=grid, vel_reso=reso, predict_time=3.0,
    )
    o = np.array([st.x, st.y, st.theta, st.v * math.cos(st.theta), st.v * math.sin(st.theta),
                  st.omega])
    ctrl.get_action(o)
    # count its samples the way it draws them (numpy arange over each window, its top
    # end appended, duplicates dropped)
    n = 1
    for d, now in ((0, st.v), (2, st.omega)):
        lo = now + ctrl.action_space.low[d] * dt
        hi = now + ctrl.action_space.high[d] * dt
        pts = np.unique(np.round(np.append(np.arange(lo, hi, reso[d]), [hi]) / 1e-8) * 1e-8)
        n *= len(pts)
    ts = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        ctrl.get_action(o)
        ts.append((time.perf_counter() - t0) * 1e3)
    return statistics.median(ts), min(ts), n


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=200)
    ap.add_argument("--peer-repeat", type=int, default=5)
    ap.add_argument("--json", default=None, help="write the figures here too")
    args = ap.parse_args()
    scen, obs = capture()
    print(f"scene: u-trap at t = {obs.t:.1f} s, robot ({obs.state.x:.2f}, {obs.state.y:.2f}), "
          f"{obs.scan.angles.size} beams, {int(np.isfinite(obs.scan.ranges).sum())} returns, "
          f"known map {obs.known.grid.width}x{obs.known.grid.height} at "
          f"{obs.known.frame.res:g} m")
    print(f"machine: {platform.machine()}, {platform.python_implementation()} "
          f"{platform.python_version()}")
    rows = {}
    print(f"\n{'controller':<16} {'median ms':>10} {'min ms':>8}")
    for name in registry.names():
        med, lo = time_controller(name, scen, obs, args.repeat)
        rows[name] = {"median_ms": med, "min_ms": lo}
        print(f"{name:<16} {med:10.3f} {lo:8.3f}")
    parts = dwa_parts(scen, obs, args.repeat)
    whole = parts.pop("step")
    print(f"DWA step (cursor kept, interleaved with its parts) {whole:.3f} ms, of which "
          "(medians, ms): " + ", ".join(f"{k} {v:.3f}" for k, v in parts.items())
          + f"; the rest (Python) {whole - sum(parts.values()):.3f}")
    runs = in_runs(["dwa"])
    r = runs["dwa"]
    print(f"DWA step inside whole runs (every built-in scenario, DWA + A*, {r['steps']} "
          f"control periods): median {r['median_ms']:.3f} ms, 90th percentile "
          f"{r['p90_ms']:.3f} ms")
    n = dwa_candidates(scen, obs)
    print(f"\nDWA window: navlab {n} velocities (20 x 40 and the braking command), 3 s horizon")
    peer = peer_dwa(scen, obs, args.peer_repeat)
    out = {"controllers": rows, "navlab_dwa_candidates": n, "dwa_parts_ms": parts,
           "in_runs": runs}
    if peer is not None:
        pmed, plo, pn = peer
        ratio = pmed / rows["dwa"]["median_ms"]
        print(f"python-motion-planning 2.x DWA: {pn} velocities, median {pmed:.1f} ms "
              f"(min {plo:.1f}) per step")
        print(f"ratio (peer / navlab, medians): {ratio:.0f}x")
        out["peer"] = {"median_ms": pmed, "min_ms": plo, "candidates": pn, "ratio": ratio}
    for what, ms in (("in runs", r["median_ms"]), ("on the frozen scene",
                                                    rows["dwa"]["median_ms"])):
        print(f"target: navlab DWA step <= 1 ms {what}: "
              f"{'met' if ms <= 1.0 else 'NOT met'} ({ms:.3f} ms, median)")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(out, fh, indent=1)


if __name__ == "__main__":
    main()
