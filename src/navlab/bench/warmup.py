"""Load (or compile) every kernel of navlab once: what ``navlab warmup`` runs.

numba compiles a kernel the first time a process calls it with new types, and keeps the
machine code in its disk cache (:mod:`navlab.core.jit`); later processes load it. The
first run after an install or an upgrade pays the compilations, in whatever command
happens to come first. :func:`warm_all` pays them all at once, family by family: the
planners' (:func:`navlab.planners.warmup.warm_planners`), the MDP's, and the
simulator's (every controller for a few control periods on a tiny scenario: the
range sensor and known map, the controllers' kernels, the swept collision checks).
Run again, it only loads them: the seconds then are what every later process pays on
its first call, and what the results' ``setup_ms`` report.

This module stands in the bench layer because it imports every layer it warms
(planners, mdp, local, sim); the library's layers import only downward.
"""

from __future__ import annotations

import time
from collections.abc import Callable

__all__ = ["FAMILIES", "warm_all"]

# A 3 x 2 m room with a box the map does not show and a person crossing: every part of
# a run (sense, plan, control, move) on a tiny map.
_SCENARIO = """
name: warmup
map: {room: [3.0, 2.0], resolution: 0.1}
world:
  add:
    - box: [1.4, 0.2, 1.6, 0.8]
  moving:
    - {radius: 0.15, waypoints: [[2.2, 0.3], [2.2, 1.7]], speed: 0.3, mode: stop}
robot: {kind: diff-drive, radius: 0.15, max_speed: 0.5, max_omega: 1.5}
start: [0.4, 1.0]
goal: [2.6, 1.0]
sensor: {beams: 90, fov_deg: 360, max_range: 2.0, noise_std: 0.01}
planner: {name: astar, margin: 0.05}
controller: {name: dwa}
sim: {dt: 0.1, time_limit: 2.0}
"""

#: Control periods each controller runs in the warm-up.
_STEPS = 8


def _mdp() -> None:
    from navlab.mdp.execute import warm_up

    warm_up()


def _simulation() -> None:
    from dataclasses import replace

    from navlab.local import registry
    from navlab.sim.navigator import Navigation
    from navlab.sim.scenario import parse_scenario

    scen = parse_scenario(_SCENARIO)
    runs = [scen.with_overrides(controller=name) for name in registry.names()]
    runs.append(scen.with_overrides(planner="none"))  # the straight line to the goal
    runs.append(replace(scen, robot=replace(scen.robot, kind="holonomic")))
    for s in runs:
        nav = Navigation(s, seed=0)
        for _ in range(_STEPS):
            if nav.step():
                break
        nav.result().to_dict()


def _families() -> dict[str, Callable[[], object]]:
    from functools import partial

    from navlab.planners.warmup import FAMILIES as PLANNERS
    from navlab.planners.warmup import warm_family

    out: dict[str, Callable[[], object]] = {f: partial(warm_family, f) for f in PLANNERS}
    out["mdp"] = _mdp
    out["simulation"] = _simulation
    return out


#: Every family :func:`warm_all` warms, in order: the planner families of
#: :data:`navlab.planners.warmup.FAMILIES`, then ``mdp`` and ``simulation``.
FAMILIES = ("graph", "graph-drivers", "incremental", "any-angle", "sampling", "roadmap",
            "field", "pose", "robot", "mdp", "simulation")


def warm_all(progress: Callable[[str, float], None] | None = None,
             families: tuple[str, ...] | None = None) -> dict[str, float]:
    """Load (or compile) the kernels of every family (or of ``families``), in order.

    Parameters
    ----------
    progress : callable, optional
        ``progress(family, seconds)`` after each family (``navlab warmup`` prints a
        line).
    families : tuple of str, optional
        A subset of :data:`FAMILIES` (default: all).

    Returns
    -------
    dict of str to float
        Wall seconds per family: the compilations on the first run after an install
        (or an edit of a kernel file), the cache loads after that.

    Raises
    ------
    InvalidOption
        An unknown family.
    """
    table = _families()
    names = FAMILIES if families is None else families
    unknown = [f for f in names if f not in table]
    if unknown:
        from navlab.core.errors import InvalidOption

        raise InvalidOption(f"unknown family {unknown[0]!r}; choose from {', '.join(FAMILIES)}")
    out: dict[str, float] = {}
    for family in names:
        t = time.perf_counter()
        table[family]()
        out[family] = time.perf_counter() - t
        if progress is not None:
            progress(family, out[family])
    return out
