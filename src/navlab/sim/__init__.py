"""The robot in a world that its map does not fully show, and the two-layer navigator.

* :mod:`navlab.sim.world`: the true map, unforeseen obstacles, moving obstacles;
  exact collisions along the motion.
* :mod:`navlab.robot.model`: holonomic and differential-drive discs with velocity and
  acceleration limits, integrated exactly.
* :mod:`navlab.sim.sensor`: a range scanner cast exactly on the true world, a bumper.
* :mod:`navlab.perception.known_map`: the robot's known map, learned from its scans.
* :mod:`navlab.sim.scenario`: scenario files (YAML) and the built-in scenarios.
* :mod:`navlab.sim.navigator`: one run: sense, plan and re-plan, control, move.

Examples
--------
>>> from navlab.sim import load_scenario, simulate
>>> run = simulate(load_scenario("corridor-box"), seed=1)
>>> run.success, run.reason, run.collisions
(True, 'goal reached', 0)
"""

from navlab.perception.known_map import KnownMap
from navlab.robot.model import Command, RobotSpec, State
from navlab.robot.scan import Scan
from navlab.sim.sensor import Bumper, RangeScanner
from navlab.sim.world import MovingDisc, Shape, World

# The navigator and the scenario files stand on navlab.local (the controllers), which
# stands on the modules above: loaded on first use, so that either import order works.
_LAZY = {
    "Navigation": "navlab.sim.navigator",
    "SimRun": "navlab.sim.navigator",
    "simulate": "navlab.sim.navigator",
    "Scenario": "navlab.sim.scenario",
    "builtin_names": "navlab.sim.scenario",
    "load_scenario": "navlab.sim.scenario",
    "parse_scenario": "navlab.sim.scenario",
}


def __getattr__(name: str) -> object:
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'navlab.sim' has no attribute {name!r}")


__all__ = [
    "Bumper",
    "Command",
    "KnownMap",
    "MovingDisc",
    "Navigation",
    "RangeScanner",
    "RobotSpec",
    "Scan",
    "Scenario",
    "Shape",
    "SimRun",
    "State",
    "World",
    "builtin_names",
    "load_scenario",
    "parse_scenario",
    "simulate",
]
