r"""Scenario files: a world, a robot, its sensors and its navigation stack, as data.

A scenario is a YAML file (keys in the spirit of IR-SIM's worlds). Every key is
checked; an error names the file, the line and the key (``corridor.yaml:14:
robot.max_speed must be a number > 0, got -1``) and the command exits 2.

.. code-block:: yaml

    name: corridor-box
    description: A corridor with a box that the map does not show.
    map:                      # the known map, one of:
      file: corridor.txt      #   a file in any format navlab reads (relative to here)
      # ascii: |              #   inline ASCII rows
      #   ##########
      #   #........#
      # room: [10.0, 2.0]     #   a W x H m room with a wall round it (one cell thick)
      # walls:                #   and walls inside it, boxes [x0, y0, x1, y1] in metres
      #   - [4.0, 0.0, 4.2, 1.2]
      resolution: 0.05        # metres per cell (if the map file has none; room: 0.1)
      origin: [0.0, 0.0]      # metres, the lower-left corner (if the file has none)
    world:                    # the truth, where it differs from the map
      add:                    # obstacles the map does not show (metres)
        - box: [x0, y0, x1, y1]
        - disc: [cx, cy, r]
        - cells: [[x, y], ...]
      remove:                 # obstacles the map shows that are not there
        - box: [x0, y0, x1, y1]
      moving:
        - {radius: 0.2, start: [x, y], velocity: [vx, vy]}
        - {radius: 0.2, waypoints: [[x, y], [x, y]], speed: 0.4, mode: bounce,
           start_time: 0.0}
        - {radius: 0.25, waypoints: [[x, y], [x, y]], speed: 0.5, mode: loop,
           behaviour: social-force}   # reacts to the robot (or orca; or a mapping
                                      # {name: orca, time_horizon: 2.0}: navlab.sim.agents)
    robot:
      kind: diff-drive        # or holonomic
      radius: 0.15
      max_speed: 0.5          # m/s
      min_speed: 0.0
      max_omega: 1.5          # rad/s
      max_accel: 1.0          # m/s^2
      max_alpha: 3.0          # rad/s^2
    start: [x, y]             # metres
    heading_deg: 0.0          # the start heading, degrees counter-clockwise from +x
    goal: [x, y]
    goal_tolerance: 0.15      # metres
    sensor:
      beams: 360
      fov_deg: 360
      max_range: 4.0
      min_range: 0.0          # metres: a return nearer than this is no reading
      noise_std: 0.01
      bumper: true
      clear_static: false     # may scans clear obstacles of the given map?
    perception:               # the obstacles that move (navlab.perception)
      prediction: tracked     # tracked (from the scan) | oracle (the truth) | none
      tracker: {}             # the tracker's options (navlab.perception.tracking)
      min_speed: 0.1          # m/s: slower tracks are left to the known map
      horizon: 3.0            # seconds over which the predicted radius grows ...
      max_growth: 0.3         # ... by at most this many m/s
      stand_time: 2.0         # seconds a moving track may stand before the map takes it
    planner:
      name: astar             # any registered planner, sipp (in time, among world.moving), or none
      options: {}             # its options (heuristic, weight, connectivity, ...)
      objective: shortest     # shortest | balanced | safest (navlab.cspace)
      margin: 0.1             # metres of inflation beyond the robot's radius
      replanner: scratch      # scratch: `name` from scratch; dstar-lite or lpastar: one
                              # incremental search kept for the run (shortest, balanced)
    controller:
      name: dwa
      params: {}              # the controller's parameters
    sim:
      dt: 0.1                 # control period, seconds
      time_limit: 60          # seconds of simulated time
      on_collision: stop      # stop | continue (the robot halts at the contact)
      stuck_time: 8.0         # seconds without progress ...
      stuck_distance: 0.2     # ... of this many metres counts as stuck
    robots: []                # more robots, each with a navigation stack of its own
      # - name: robot-2       # (default robot-2, robot-3, ...; the first is robot-1)
      #   start: [x, y]
      #   goal: [x, y]
      #   heading_deg: 0.0
      #   robot: {}           # the robot: keys that differ from the first's
      #   controller: {}      # name, params (default: the first's)

Each robot sees the others only through its own scan (as moving discs; they do not see
what it plans), and the people who react see every robot (:class:`~navlab.sim.navigator.Fleet`).

Every section but ``map``, ``start`` and ``goal`` may be left out (the defaults are
shown above).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from importlib import resources
from pathlib import Path
from typing import TYPE_CHECKING, Any

import yaml

from navlab.core.errors import InvalidOption, MapFormatError, NavlabError
from navlab.core.grid import GridMap
from navlab.core.suggest import with_suggestion
from navlab.perception.prediction import PREDICTIONS
from navlab.robot.model import KINDS, RobotSpec
from navlab.sim.agents import BEHAVIOURS, ReactiveDisc
from navlab.sim.agents import DEFAULTS as BEHAVIOUR_DEFAULTS
from navlab.sim.sensor import Bumper, RangeScanner
from navlab.sim.world import MODES, MovingDisc, Shape, World, rasterize

if TYPE_CHECKING:  # pragma: no cover
    from navlab.sim.car import CarScenario

__all__ = [
    "REPLANNERS",
    "PerceptionConfig",
    "PlannerConfig",
    "Scenario",
    "SimConfig",
    "builtin_names",
    "builtin_path",
    "load_moving",
    "load_scenario",
    "parse_scenario",
]

#: Planners that are not in the registry: ``sipp`` plans in time among the scenario's
#: moving obstacles (:mod:`navlab.planners.temporal`), from scratch, shortest time.
TEMPORAL_PLANNERS = ("sipp",)

#: How the navigator re-plans. ``scratch``: the scenario's planner from scratch on the
#: changed map; ``dstar-lite`` / ``lpastar``: one incremental re-planner
#: (:mod:`navlab.planners.incremental`) kept for the run, told which cells of the
#: C-space changed and where the robot is, and asked again.
REPLANNERS = ("scratch", "dstar-lite", "lpastar")

_TOP = ("name", "description", "map", "world", "robot", "start", "heading_deg", "goal",
        "goal_tolerance", "sensor", "perception", "planner", "controller", "sim", "robots",
        "goal_heading_deg", "heading_tolerance_deg")


@dataclass(frozen=True)
class PlannerConfig:
    """The global layer: which planner, on what C-space, re-planning how."""

    name: str | None = "astar"
    options: Mapping[str, Any] = field(default_factory=dict)
    objective: str = "shortest"
    margin: float = 0.1
    replanner: str = "scratch"


@dataclass(frozen=True)
class PerceptionConfig:
    """What the robot makes of the obstacles its map lacks (``perception:``).

    ``prediction``: ``tracked`` (the scan's unexplained returns tracked,
    :class:`~navlab.perception.tracking.Tracker`; the ones that move predicted at
    constant velocity, :class:`~navlab.perception.prediction.TrackedPredictor`), ``oracle``
    (the true moving obstacles, for ablations) or ``none`` (every return is a static
    point of the known map, as before tracking). With a prediction, the returns of a
    moving obstacle are not written into the known map and the cells its disc covers
    are cleared there (no trails). ``tracker``: the tracker's options; ``min_speed``,
    ``horizon``, ``max_growth``, ``stand_time`` (seconds a moving track may stand before
    it is left to the known map again): the tracked predictor's.
    """

    prediction: str = "tracked"
    tracker: Mapping[str, Any] = field(default_factory=dict)
    min_speed: float = 0.1
    horizon: float = 3.0
    max_growth: float = 0.3
    stand_time: float = 2.0


@dataclass(frozen=True)
class SimConfig:
    """Time and termination."""

    dt: float = 0.1
    time_limit: float = 60.0
    on_collision: str = "stop"
    stuck_time: float = 8.0
    stuck_distance: float = 0.2


@dataclass(frozen=True)
class Scenario:
    """A parsed, checked scenario (see the module notes for the file format)."""

    name: str
    description: str
    source: str
    known: GridMap
    add: tuple[Shape, ...]
    remove: tuple[Shape, ...]
    moving: tuple[MovingDisc | ReactiveDisc, ...]
    robot: RobotSpec
    start: tuple[float, float]
    heading: float
    goal: tuple[float, float]
    goal_tolerance: float
    sensor: RangeScanner
    bumper: Bumper | None
    clear_static: bool
    planner: PlannerConfig
    controller: str
    controller_params: Mapping[str, Any]
    sim: SimConfig
    perception: PerceptionConfig = PerceptionConfig()
    #: this robot's name, and the other robots of the scenario (each a scenario of its
    #: own: start, goal, heading, robot, controller; the rest shared)
    robot_name: str = "robot-1"
    others: tuple[Scenario, ...] = ()

    @property
    def fleet(self) -> tuple[Scenario, ...]:
        """Every robot's scenario, this one first."""
        return (self, *self.others)

    def world(self) -> World:
        """The world this scenario describes."""
        return World(self.known, add=self.add, remove=self.remove, moving=self.moving)

    def with_overrides(self, *, controller: str | None = None, planner: str | None = None,
                       time_limit: float | None = None,
                       controller_params: Mapping[str, Any] | None = None,
                       replanner: str | None = None,
                       prediction: str | None = None) -> Scenario:
        """A copy with the command line's choices (``planner="none"`` runs without one).

        A different controller starts from its own default parameters (the file's were
        for its controller), unless ``controller_params`` are given.
        """
        s = self
        if controller is not None and controller != s.controller:
            s = replace(s, controller=controller, controller_params=controller_params or {})
        elif controller_params is not None:
            s = replace(s, controller_params=controller_params)
        if planner is not None:
            s = replace(s, planner=replace(s.planner, name=None if planner == "none" else planner))
        if replanner is not None:
            if replanner not in REPLANNERS:
                raise InvalidOption(with_suggestion(
                    f"--replanner must be one of {', '.join(REPLANNERS)}, got {replanner!r}",
                    replanner, REPLANNERS))
            s = replace(s, planner=replace(s.planner, replanner=replanner))
        if prediction is not None:
            if prediction not in PREDICTIONS:
                raise InvalidOption(with_suggestion(
                    f"--prediction must be one of {', '.join(PREDICTIONS)}, got {prediction!r}",
                    prediction, PREDICTIONS))
            s = replace(s, perception=replace(s.perception, prediction=prediction))
        if time_limit is not None:
            s = replace(s, sim=replace(s.sim, time_limit=_num(time_limit, "--time-limit",
                                                               lo=0, strict=True)))
        if s.others:          # the command line's choices are every robot's
            s = replace(s, others=tuple(o.with_overrides(
                controller=controller, planner=planner, time_limit=time_limit,
                controller_params=controller_params, replanner=replanner,
                prediction=prediction) for o in s.others))
        return s


# ------------------------------------------------------------------ checking
class _Doc:
    """The YAML text's key lines, for error messages that name a line."""

    def __init__(self, text: str, path: str) -> None:
        self.path = path
        self.lines: dict[str, int] = {}
        try:
            node = yaml.compose(text, Loader=yaml.SafeLoader)
        except yaml.YAMLError:
            node = None
        if node is not None:
            self._walk(node, "")

    def _walk(self, node: Any, prefix: str) -> None:
        if isinstance(node, yaml.MappingNode):
            for k, v in node.value:
                if isinstance(k, yaml.ScalarNode):
                    key = f"{prefix}{k.value}"
                    self.lines[key] = k.start_mark.line + 1
                    self._walk(v, key + ".")
        elif isinstance(node, yaml.SequenceNode):
            for i, v in enumerate(node.value):
                key = f"{prefix[:-1]}[{i}]"
                self.lines[key] = v.start_mark.line + 1
                self._walk(v, key + ".")

    def error(self, key: str, message: str) -> MapFormatError:
        line = None
        k = key
        while k:
            if k in self.lines:
                line = self.lines[k]
                break
            k = k.rsplit(".", 1)[0] if "." in k else (k.rsplit("[", 1)[0] if "[" in k else "")
        return MapFormatError(self.path, f"{key}: {message}", line=line)


def _num(value: Any, key: str, *, lo: float = -math.inf, strict: bool = False,
         hi: float = math.inf) -> float:
    ok = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
    if ok:
        ok = (value > lo if strict else value >= lo) and value <= hi
    if not ok:
        bits = []
        if math.isfinite(lo):
            bits.append(f"{'>' if strict else '>='} {lo:g}")
        if math.isfinite(hi):
            bits.append(f"<= {hi:g}")
        rng = (" " + " and ".join(bits)) if bits else ""
        raise InvalidOption(f"must be a number{rng}, got {value!r}")
    return float(value)


def _point(value: Any, n: int = 2) -> tuple[float, ...]:
    if not isinstance(value, (list, tuple)) or len(value) != n:
        raise InvalidOption(f"must be a list of {n} numbers, got {value!r}")
    return tuple(_num(v, "") for v in value)


def _mapping(value: Any, keys: Sequence[str]) -> dict[str, Any]:
    if value is None:
        return {}
    if not isinstance(value, dict):
        raise InvalidOption(f"must be a mapping of {', '.join(keys)}, got {value!r}")
    unknown = [k for k in value if k not in keys]
    if unknown:
        raise _Unknown(str(unknown[0]), keys)
    return dict(value)


class _Unknown(InvalidOption):
    def __init__(self, key: str, keys: Sequence[str]) -> None:
        self.key = key
        super().__init__(with_suggestion(f"unknown key; expected one of {', '.join(keys)}",
                                         key, keys))


class _Bad(InvalidOption):
    """A sub-field's value at fault (``_field`` names ``key.field`` and its line)."""

    def __init__(self, key: str, message: str) -> None:
        self.key = key
        super().__init__(message)


def _field(doc: _Doc, key: str, fn: Any, *args: Any, **kw: Any) -> Any:
    """Run a check; turn its InvalidOption into an error naming ``key`` and its line."""
    try:
        return fn(*args, **kw)
    except (_Unknown, _Bad) as e:
        raise doc.error(f"{key}.{e.key}" if key else e.key, str(e)) from None
    except MapFormatError:
        raise
    except NavlabError as e:
        msg = str(e)
        # the model classes name their own key first ("robot.max_speed must be ...")
        first, _, rest = msg.partition(" ")
        if key and (first == key or first.startswith(key + ".")):
            raise doc.error(first.rstrip(":"), rest) from None
        raise doc.error(key, msg) from None


def _shape(item: Any) -> Shape:
    if not isinstance(item, dict) or len(item) != 1:
        raise InvalidOption(f"must be one of box: [x0, y0, x1, y1], disc: [cx, cy, r] or "
                            f"cells: [[x, y], ...], got {item!r}")
    kind, data = next(iter(item.items()))
    if kind == "box":
        return Shape("box", _point(data, 4))
    if kind == "disc":
        cx, cy, r = _point(data, 3)
        _num(r, "", lo=0, strict=True)
        return Shape("disc", (cx, cy, r))
    if kind == "cells":
        if not isinstance(data, list):
            raise InvalidOption(f"cells must be a list of [x, y], got {data!r}")
        flat: list[float] = []
        for c in data:
            if (not isinstance(c, (list, tuple)) or len(c) != 2
                    or not all(isinstance(v, int) and not isinstance(v, bool) for v in c)):
                raise InvalidOption(f"cells must be [x, y] pairs of integers, got {c!r}")
            flat.extend(float(v) for v in c)
        return Shape("cells", tuple(flat))
    raise InvalidOption(f"unknown shape {kind!r}; use box, disc or cells")


def _moving(item: Any) -> MovingDisc | ReactiveDisc:
    d = _mapping(item, ("radius", "start", "velocity", "waypoints", "speed", "mode",
                        "start_time", "behaviour"))

    def sub(name: str, fn: Any, *args: Any, **kw: Any) -> Any:
        try:
            return fn(*args, **kw)
        except InvalidOption as e:
            raise _Bad(name, str(e)) from None

    if "radius" not in d:
        raise InvalidOption("needs a radius (metres)")
    radius = sub("radius", _num, d["radius"], "", lo=0, strict=True)
    start_time = sub("start_time", _num, d.get("start_time", 0.0), "", lo=0)
    if "velocity" in d:
        if "waypoints" in d or "speed" in d:
            raise InvalidOption("give either start and velocity, or waypoints and speed")
        if "start" not in d:
            raise InvalidOption("a constant-velocity disc needs a start [x, y]")
        if "behaviour" in d:
            raise _Bad("behaviour", "a disc that reacts walks waypoints at a speed (no "
                                    "velocity)")
        return MovingDisc(radius, (sub("start", _point, d["start"]),),
                          velocity=sub("velocity", _point, d["velocity"]),
                          start_time=start_time)
    wps = d.get("waypoints")
    if not isinstance(wps, list) or len(wps) < 2:
        raise InvalidOption("needs waypoints (at least two [x, y]) and a speed, or start and "
                            "velocity")
    pts = tuple(sub(f"waypoints[{i}]", _point, p) for i, p in enumerate(wps))
    speed = sub("speed", _num, d.get("speed"), "", lo=0, strict=True) if "speed" in d else None
    if speed is None:
        raise InvalidOption("waypoints need a speed (m/s)")
    mode = d.get("mode", "loop")
    if mode not in MODES:
        raise _Bad("mode", f"must be one of {', '.join(MODES)}, got {mode!r}")
    if "behaviour" in d:
        b = d["behaviour"]
        spec = dict(b) if isinstance(b, dict) else {"name": b}
        name = spec.pop("name", None)
        if name not in BEHAVIOURS:
            raise _Bad("behaviour", f"must be one of {', '.join(BEHAVIOURS)} (or a mapping "
                                    f"with name: and its parameters), got {name!r}")
        params = {}
        for k, v in spec.items():
            if k not in BEHAVIOUR_DEFAULTS[name]:
                raise _Bad(f"behaviour.{k}", f"unknown {name} parameter; known: "
                                             f"{', '.join(sorted(BEHAVIOUR_DEFAULTS[name]))}")
            params[k] = sub(f"behaviour.{k}", _num, v, "", lo=0, strict=True)
        return ReactiveDisc(radius, pts, speed, mode=mode, behaviour=name,
                            start_time=start_time, params=params)
    return MovingDisc(radius, pts, speed=speed, mode=mode, start_time=start_time)


def _load_known(doc: _Doc, spec: Any, base: Path) -> GridMap:
    from navlab.io import load_map
    from navlab.io.ascii import parse_ascii

    d = _field(doc, "map", _mapping, spec,
               ("file", "ascii", "room", "walls", "resolution", "origin", "unknown"))
    if sum(k in d for k in ("file", "ascii", "room")) != 1:
        raise doc.error("map", "give exactly one of file: PATH, ascii: ROWS or room: [W, H]")
    if "walls" in d and "room" not in d:
        raise doc.error("map.walls", "walls go with room: [W, H] (draw them in the file otherwise)")
    if "room" in d:
        return _room(doc, d)
    if "file" in d:
        if not isinstance(d["file"], str):
            raise doc.error("map.file", f"must be a file name, got {d['file']!r}")
        f = Path(d["file"])
        path = f if f.is_absolute() else base / f
        unknown = d.get("unknown", "blocked")
        grid = load_map(path, unknown=unknown)
    else:
        if not isinstance(d["ascii"], str):
            raise doc.error("map.ascii", "must be a block of text rows")
        line = doc.lines.get("map.ascii", 0)
        try:
            grid = parse_ascii(d["ascii"].strip("\n"), f"{doc.path} (map.ascii, from line {line})")
        except MapFormatError as e:
            raise MapFormatError(doc.path, f"map.ascii: {e.reason}",
                                 line=(line + (e.line or 0)) if line else None) from None
    res = grid.resolution
    if "resolution" in d:
        res = _field(doc, "map.resolution", _num, d["resolution"], "", lo=0, strict=True)
    if res is None:
        raise doc.error("map", "the map has no resolution: give map.resolution (metres per cell)")
    origin = grid.origin
    if "origin" in d:
        ox, oy = _field(doc, "map.origin", _point, d["origin"])
        origin = (ox, oy, 0.0)
    if origin[2] != 0.0:
        raise doc.error("map", f"the map's origin yaw {origin[2]} is not 0; the simulator "
                        "needs an axis-aligned map")
    return grid.replace(resolution=res, origin=origin, name=grid.name or "map")


def _room(doc: _Doc, d: dict[str, Any]) -> GridMap:
    """``room: [W, H]`` metres with a wall round it, and ``walls`` (boxes) inside."""
    import numpy as np

    w_m, h_m = _field(doc, "map.room", _point, d["room"])
    res = _field(doc, "map.resolution", _num, d.get("resolution", 0.1), "", lo=0, strict=True)
    cols, rows = round(w_m / res), round(h_m / res)
    if cols < 3 or rows < 3 or abs(cols * res - w_m) > 1e-6 or abs(rows * res - h_m) > 1e-6:
        raise doc.error("map.room", f"must be at least 3 cells a side and a whole number of "
                        f"cells ({res:g} m), got {w_m:g} x {h_m:g} m")
    occ = np.zeros((rows, cols), dtype=bool)
    occ[0, :] = occ[-1, :] = occ[:, 0] = occ[:, -1] = True
    origin = (0.0, 0.0)
    if "origin" in d:
        origin = _field(doc, "map.origin", _point, d["origin"])
    grid = GridMap(occ, resolution=res, origin=(origin[0], origin[1], 0.0), name="room")
    walls = d.get("walls") or []
    if not isinstance(walls, list):
        raise doc.error("map.walls", "must be a list of boxes [x0, y0, x1, y1] (metres)")
    for i, wall in enumerate(walls):
        shape = Shape("box", _field(doc, f"map.walls[{i}]", _point, wall, 4))
        occ |= rasterize(shape, grid)
    return GridMap(occ, resolution=res, origin=grid.origin, name="room")


def parse_scenario(text: str, path: str | Path = "<string>", *, base: Path | None = None
                   ) -> Scenario:
    """Parse and check a round robot's scenario (:func:`parse_any` reads cars too)."""
    s = parse_any(text, path, base=base)
    if not isinstance(s, Scenario):
        raise MapFormatError(str(path), "robot.kind: car: a car's scenario; read it with "
                             "navlab.sim.scenario.parse_any (navlab simulate does)")
    return s


def parse_any(text: str, path: str | Path = "<string>", *, base: Path | None = None
              ) -> Scenario | CarScenario:
    r"""Parse and check a scenario's YAML text.

    Raises
    ------
    MapFormatError
        With the file, line and key at fault.

    Examples
    --------
    >>> s = parse_scenario('''
    ... map: {ascii: "....\\n....", resolution: 0.5}
    ... start: [0.25, 0.25]
    ... goal: [1.75, 0.75]
    ... ''')
    >>> s.known.shape, s.robot.kind, s.controller, s.planner.name
    ((2, 4), 'diff-drive', 'dwa', 'astar')
    >>> parse_scenario("map: {ascii: '..', resolution: 1}\nstart: [0.5, 0.5]\ngoal: [1.5, 0.5]\n"
    ...                "robot: {max_speed: -1}\n")
    Traceback (most recent call last):
    ...
    navlab.core.errors.MapFormatError: <string>:4: robot.max_speed: must be a number > 0, got -1
    """
    path = str(path)
    base = base if base is not None else (Path(path).parent if path != "<string>" else Path("."))
    doc = _Doc(text, path)
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        raise MapFormatError(path, f"not valid YAML: {getattr(e, 'problem', e)}",
                             line=mark.line + 1 if mark is not None else None) from None
    if not isinstance(data, dict):
        raise MapFormatError(path, "a scenario is a YAML mapping (map:, start:, goal:, ...)")
    top = _field(doc, "", _mapping, data, _TOP)
    for req in ("map", "start", "goal"):
        if req not in top:
            raise MapFormatError(path, f"{req}: missing (a scenario needs map, start and goal)")
    known = _load_known(doc, top["map"], base)

    w = _field(doc, "world", _mapping, top.get("world"), ("add", "remove", "moving"))
    shapes: dict[str, tuple[Shape, ...]] = {}
    for key in ("add", "remove"):
        items = w.get(key) or []
        if not isinstance(items, list):
            raise doc.error(f"world.{key}", "must be a list of shapes")
        shapes[key] = tuple(_field(doc, f"world.{key}[{i}]", _shape, it)
                            for i, it in enumerate(items))
        for i, s in enumerate(shapes[key]):
            _field(doc, f"world.{key}[{i}]", rasterize, s, known)
    moving_items = w.get("moving") or []
    if not isinstance(moving_items, list):
        raise doc.error("world.moving", "must be a list of moving discs")
    moving = tuple(_field(doc, f"world.moving[{i}]", _moving, it)
                   for i, it in enumerate(moving_items))

    if isinstance(top.get("robot"), dict) and top["robot"].get("kind") == "car":
        return _car_scenario(doc, top, known, shapes, moving, str(path))
    for key in ("goal_heading_deg", "heading_tolerance_deg"):
        if key in top:
            raise doc.error(key, "goes with a car (robot: {kind: car, ...}): a round robot "
                                 "reaches its goal facing any way")
    robot_keys = ("kind", *(k for k in RobotSpec.__dataclass_fields__ if k != "kind"))
    r = _field(doc, "robot", _mapping, top.get("robot"), robot_keys)
    if "kind" in r and r["kind"] not in KINDS:
        raise doc.error("robot.kind", f"must be one of {', '.join((*KINDS, 'car'))}, "
                        f"got {r['kind']!r}")
    for k, v in r.items():
        if k != "kind":
            _field(doc, f"robot.{k}", _num, v, "", lo=-math.inf)
    robot = _field(doc, "robot", RobotSpec, **r)
    robot_doc = r

    start = _field(doc, "start", _point, top["start"])
    goal = _field(doc, "goal", _point, top["goal"])
    heading = math.radians(_field(doc, "heading_deg", _num, top.get("heading_deg", 0.0), ""))
    tol = _field(doc, "goal_tolerance", _num, top.get("goal_tolerance", 0.15), "",
                 lo=0, strict=True)

    sd = _field(doc, "sensor", _mapping, top.get("sensor"),
                ("beams", "fov_deg", "max_range", "min_range", "noise_std", "bumper",
                 "bumper_skin", "clear_static"))
    sens_kw: dict[str, Any] = {}
    if "beams" in sd:
        sens_kw["beams"] = sd["beams"]
    if "fov_deg" in sd:
        sens_kw["fov"] = math.radians(_field(doc, "sensor.fov_deg", _num, sd["fov_deg"], "",
                                             lo=0, strict=True, hi=360))
    for k in ("max_range", "min_range", "noise_std"):
        if k in sd:
            sens_kw[k] = _field(doc, f"sensor.{k}", _num, sd[k], "", lo=0)
    sensor = _field(doc, "sensor", RangeScanner, **sens_kw)
    for k in ("bumper", "clear_static"):
        if k in sd and not isinstance(sd[k], bool):
            raise doc.error(f"sensor.{k}", f"must be true or false, got {sd[k]!r}")
    bumper = (Bumper(_field(doc, "sensor.bumper_skin", _num, sd.get("bumper_skin", 0.01), "",
                            lo=0, strict=True))
              if sd.get("bumper", True) else None)

    perception = _perception(doc, top.get("perception"))

    pd = _field(doc, "planner", _mapping, top.get("planner"),
                ("name", "options", "objective", "margin", "replanner"))
    pname = pd.get("name", "astar")
    if pname is not None and not isinstance(pname, str):
        raise doc.error("planner.name", f"must be a planner name or none, got {pname!r}")
    if pname not in (None, "none", *TEMPORAL_PLANNERS):
        from navlab.planners import registry

        _field(doc, "planner.name", registry.get, pname)
    opts = pd.get("options") or {}
    if not isinstance(opts, dict):
        raise doc.error("planner.options", "must be a mapping of planner options")
    objective = pd.get("objective", "shortest")
    objectives = ("shortest", "balanced", "safest")
    if objective not in objectives:
        raise doc.error("planner.objective", with_suggestion(
            f"must be shortest, balanced or safest, got {objective!r}", objective, objectives))
    replanner = pd.get("replanner", "scratch")
    if replanner not in REPLANNERS:
        raise doc.error("planner.replanner", with_suggestion(
            f"must be one of {', '.join(REPLANNERS)}, got {replanner!r}", replanner, REPLANNERS))
    if pname in TEMPORAL_PLANNERS:
        for key, ok in (("objective", "shortest"), ("replanner", "scratch")):
            if pd.get(key, ok) != ok:
                raise doc.error(f"planner.{key}", f"{pname} plans the earliest arrival from "
                                f"scratch: {key} must be {ok}, got {pd[key]!r}")
    planner = PlannerConfig(
        name=None if pname in (None, "none") else pname, options=dict(opts),
        objective=objective,
        margin=_field(doc, "planner.margin", _num, pd.get("margin", 0.1), "", lo=0),
        replanner=replanner)

    cname, params = _controller(doc, "controller", top.get("controller"), "dwa", {})

    sm = _field(doc, "sim", _mapping, top.get("sim"),
                ("dt", "time_limit", "on_collision", "stuck_time", "stuck_distance"))
    if sm.get("on_collision", "stop") not in ("stop", "continue"):
        raise doc.error("sim.on_collision", with_suggestion(
            f"must be stop or continue, got {sm.get('on_collision')!r}",
            sm.get("on_collision"), ("stop", "continue")))
    sim = SimConfig(
        dt=_field(doc, "sim.dt", _num, sm.get("dt", 0.1), "", lo=0, strict=True, hi=1.0),
        time_limit=_field(doc, "sim.time_limit", _num, sm.get("time_limit", 60.0), "",
                          lo=0, strict=True),
        on_collision=sm.get("on_collision", "stop"),
        stuck_time=_field(doc, "sim.stuck_time", _num, sm.get("stuck_time", 8.0), "",
                          lo=0, strict=True),
        stuck_distance=_field(doc, "sim.stuck_distance", _num, sm.get("stuck_distance", 0.2),
                              "", lo=0),
    )
    name = top.get("name") or Path(path).stem.removesuffix(".scenario")
    scen = Scenario(
        name=str(name), description=str(top.get("description") or "").strip(), source=path,
        known=known, add=shapes["add"], remove=shapes["remove"], moving=moving, robot=robot,
        start=(start[0], start[1]), heading=heading, goal=(goal[0], goal[1]),
        goal_tolerance=tol, sensor=sensor, bumper=bumper,
        clear_static=bool(sd.get("clear_static", False)), planner=planner,
        controller=cname, controller_params=dict(params), sim=sim, perception=perception)
    _check_endpoints(doc, scen)
    if top.get("robots"):
        scen = replace(scen, others=_robots(doc, top["robots"], scen, robot_doc))
    return scen


def _car_scenario(doc: _Doc, top: dict[str, Any], known: GridMap, shapes: dict[str, Any],
                  moving: tuple[Any, ...], path: str) -> CarScenario:
    """A car's scenario (``robot: {kind: car}``; :mod:`navlab.sim.car`)."""
    import numpy as np

    from navlab.geometry.footprint import poses_collide
    from navlab.local.car import CAR_CONTROLLERS
    from navlab.robot.car import CarSpec
    from navlab.sim.car import CarScenario

    allowed = ("kind", *CarSpec.__dataclass_fields__)
    r = _field(doc, "robot", _mapping, top.get("robot"), allowed)
    for k, v in r.items():
        if k != "kind":
            _field(doc, f"robot.{k}", _num, v, "", lo=-math.inf)
    car = _field(doc, "robot", CarSpec, **{k: v for k, v in r.items() if k != "kind"})
    for key in ("sensor", "perception", "robots"):
        if top.get(key):
            raise doc.error(key, f"{key} is not simulated for a car yet (a car drives on its "
                                 "known map; leave it out)")
    if any(not isinstance(m, MovingDisc) for m in moving):
        raise doc.error("world.moving", "people who react are not simulated with a car yet")
    start = _field(doc, "start", _point, top["start"])
    goal = _field(doc, "goal", _point, top["goal"])
    heading = math.radians(_field(doc, "heading_deg", _num, top.get("heading_deg", 0.0),
                                     ""))
    gh = math.radians(_field(doc, "goal_heading_deg", _num,
                                top.get("goal_heading_deg", 0.0), ""))
    tol = _field(doc, "goal_tolerance", _num, top.get("goal_tolerance", 0.1), "",
                    lo=0, strict=True)
    htol = math.radians(_field(doc, "heading_tolerance_deg", _num,
                                  top.get("heading_tolerance_deg", 10.0), "", lo=0,
                                  strict=True, hi=180))
    pd = _field(doc, "planner", _mapping, top.get("planner"),
                   ("name", "options", "margin", "turn_margin"))
    if pd.get("name", "hybrid-astar") not in ("hybrid-astar", "lattice"):
        raise doc.error("planner.name", f"a car plans with hybrid-astar or lattice, got "
                                        f"{pd.get('name')!r}")
    opts = pd.get("options") or {}
    if not isinstance(opts, dict):
        raise doc.error("planner.options", "must be a mapping of planner options")
    cd = _field(doc, "controller", _mapping, top.get("controller"), ("name", "follow"))
    cname = cd.get("name", "pure-pursuit")
    follow = cd.get("follow", "path")
    if follow not in ("path", "trajectory"):
        raise doc.error("controller.follow", f"must be path or trajectory, got {follow!r}")
    if cname not in CAR_CONTROLLERS:
        raise doc.error("controller.name", f"must be one of {', '.join(CAR_CONTROLLERS)} for a "
                                           f"car, got {cname!r}")
    sm = _field(doc, "sim", _mapping, top.get("sim"), ("dt", "time_limit",
                                                           "replan_error"))
    scen = CarScenario(
        name=str(top.get("name") or Path(path).stem), source=path,
        description=str(top.get("description") or "").strip(), known=known,
        add=shapes["add"], remove=shapes["remove"], moving=tuple(moving), robot=car,
        start=(start[0], start[1]), heading=heading, goal=(goal[0], goal[1]), goal_heading=gh,
        goal_tolerance=tol, heading_tolerance=htol, controller=cname, follow=follow,
        margin=_field(doc, "planner.margin", _num, pd.get("margin", 0.05), "", lo=0),
        turn_margin=_field(doc, "planner.turn_margin", _num, pd.get("turn_margin", 0.1),
                              "", lo=0),
        planner_options=dict(opts),
        dt=_field(doc, "sim.dt", _num, sm.get("dt", 0.05), "", lo=0, strict=True,
                     hi=0.5),
        time_limit=_field(doc, "sim.time_limit", _num, sm.get("time_limit", 60.0), "",
                             lo=0, strict=True),
        replan_error=_field(doc, "sim.replan_error", _num, sm.get("replan_error", 0.3),
                               "", lo=0, strict=True))
    world = scen.world()
    f = world.frame
    fp = car.footprint.scaled(1.0 / f.res)
    for key, (x, y), th in (("start", scen.start, scen.heading),
                            ("goal", scen.goal, scen.goal_heading)):
        cx, cy = f.to_cell((x, y)).tolist()
        if poses_collide(world.true.occupancy, np.zeros(known.shape), fp, [(cx, cy, th)])[0]:
            raise doc.error(key, f"the car ({car.length:g} x {car.width:g} m) at ({x:g}, {y:g}) "
                                 f"facing {math.degrees(th):g} deg touches an obstacle or "
                                 "leaves the map")
    return scen


def _controller(doc: _Doc, key: str, value: Any, name: str,
                params: Mapping[str, Any]) -> tuple[str, dict[str, Any]]:
    """``controller: {name, params}`` checked; missing keys from ``name`` and ``params``."""
    cd = _field(doc, key, _mapping, value, ("name", "params"))
    cname = cd.get("name", name)
    from navlab.local import registry as controllers

    _field(doc, f"{key}.name", controllers.get, cname)
    own = cd.get("params")
    if own is None:
        own = dict(params) if cname == name else {}
    if not isinstance(own, dict):
        raise doc.error(f"{key}.params", "must be a mapping of parameters")
    from navlab.local.base import check_params

    cls = controllers.get(cname)
    _field(doc, f"{key}.params", check_params, cname, own, cls.defaults, cls.choices)
    return cname, dict(own)


def _robots(doc: _Doc, items: Any, first: Scenario,
            robot_doc: Mapping[str, Any]) -> tuple[Scenario, ...]:
    """The ``robots:`` list, each robot a copy of the first's scenario.

    Its own start, goal, heading, robot and controller; starts clear of one another.
    """
    if not isinstance(items, list):
        raise doc.error("robots", "must be a list of robots (start, goal, ...)")
    out: list[Scenario] = []
    names = {first.robot_name}
    robot_keys = ("kind", *(k for k in RobotSpec.__dataclass_fields__ if k != "kind"))
    for i, item in enumerate(items):
        key = f"robots[{i}]"
        d = _field(doc, key, _mapping, item,
                   ("name", "start", "goal", "heading_deg", "robot", "controller"))
        for req in ("start", "goal"):
            if req not in d:
                raise doc.error(key, f"{req}: missing (each robot needs a start and a goal)")
        name = str(d.get("name") or f"robot-{i + 2}")
        if name in names:
            raise doc.error(f"{key}.name", f"{name!r} is another robot's name too")
        names.add(name)
        own = _field(doc, f"{key}.robot", _mapping, d.get("robot"), robot_keys)
        if "kind" in own and own["kind"] not in KINDS:
            raise doc.error(f"{key}.robot.kind",
                            f"must be one of {', '.join(KINDS)}, got {own['kind']!r}")
        for k, v in own.items():
            if k != "kind":
                _field(doc, f"{key}.robot.{k}", _num, v, "", lo=-math.inf)
        robot = _field(doc, f"{key}.robot", RobotSpec, **{**robot_doc, **own})
        start = _field(doc, f"{key}.start", _point, d["start"])
        goal = _field(doc, f"{key}.goal", _point, d["goal"])
        heading = math.radians(_field(doc, f"{key}.heading_deg", _num,
                                      d.get("heading_deg", 0.0), ""))
        cname, params = _controller(doc, f"{key}.controller", d.get("controller"),
                                    first.controller, first.controller_params)
        s = replace(first, robot=robot, start=(start[0], start[1]), heading=heading,
                    goal=(goal[0], goal[1]), controller=cname, controller_params=params,
                    robot_name=name)
        _check_endpoints(doc, s, prefix=f"{key}.")
        for o in (first, *out):
            gap = math.hypot(s.start[0] - o.start[0], s.start[1] - o.start[1])
            if gap < s.robot.radius + o.robot.radius:
                raise doc.error(f"{key}.start", f"({s.start[0]:g}, {s.start[1]:g}) m: the "
                                f"robot overlaps {o.robot_name} at its start")
        out.append(s)
    return tuple(out)


def _perception(doc: _Doc, value: Any) -> PerceptionConfig:
    pe = _field(doc, "perception", _mapping, value,
                ("prediction", "tracker", "min_speed", "horizon", "max_growth", "stand_time"))
    pred = pe.get("prediction", "tracked")
    if pred not in PREDICTIONS:
        raise doc.error("perception.prediction", with_suggestion(
            f"must be one of {', '.join(PREDICTIONS)}, got {pred!r}", pred, PREDICTIONS))
    topts = pe.get("tracker") or {}
    if not isinstance(topts, dict):
        raise doc.error("perception.tracker", "must be a mapping of tracker options")
    from navlab.perception.tracking import DEFAULTS, check_options

    _field(doc, "perception.tracker", _mapping, topts, tuple(DEFAULTS))
    try:
        check_options(topts)
    except InvalidOption as e:
        raise doc.error("perception.tracker", str(e)) from None
    nums = {k: _field(doc, f"perception.{k}", _num, pe.get(k, d), "", lo=0)
            for k, d in (("min_speed", 0.1), ("horizon", 3.0), ("max_growth", 0.3),
                         ("stand_time", 2.0))}
    return PerceptionConfig(prediction=pred, tracker=dict(topts), **nums)


def _check_endpoints(doc: _Doc, s: Scenario, prefix: str = "") -> None:
    """Start and goal on the map; the robot's disc at the start free in the true world."""
    from navlab.geometry.frame import Frame

    f = Frame(s.known)
    xmin, xmax, ymin, ymax = f.extent
    for key, (x, y) in (("start", s.start), ("goal", s.goal)):
        if not (xmin <= x < xmax and ymin <= y < ymax):
            raise doc.error(prefix + key, f"({x:g}, {y:g}) m is outside the map "
                            f"(x in [{xmin:g}, {xmax:g}), y in [{ymin:g}, {ymax:g}) m)")
    world = s.world()
    gap = world.clearance(s.start[0], s.start[1], 0.0, s.robot.radius + 1.0)
    if gap < s.robot.radius:
        raise doc.error(prefix + "start", f"the robot (radius {s.robot.radius:g} m) at "
                        f"({s.start[0]:g}, {s.start[1]:g}) overlaps an obstacle "
                        f"({gap:.3g} m from it)")


# ------------------------------------------------------------------ loading
def builtin_path(name: str) -> Path:
    """The file of a built-in scenario (a round robot's, or a car's)."""
    folder = Path(str(resources.files("navlab") / "data" / "scenarios"))
    if name in car_builtin_names():
        return folder / "cars" / f"{name}.yaml"
    return folder / f"{name}.yaml"


def car_builtin_names() -> list[str]:
    """The built-in car scenarios, sorted (``navlab simulate`` runs them too).

    Examples
    --------
    >>> car_builtin_names()
    ['garage', 'narrow-turn', 'parallel-parking']
    """
    folder = Path(str(resources.files("navlab") / "data" / "scenarios" / "cars"))
    return sorted(p.stem for p in folder.glob("*.yaml"))


def load_any(source: str | Path) -> Scenario | CarScenario:
    """A built-in scenario (a round robot's or a car's) by name, or a scenario file."""
    text_source = str(source)
    name = text_source.removeprefix("builtin:")
    if name in car_builtin_names() and not Path(text_source).is_file():
        p = builtin_path(name)
        return parse_any(p.read_text(encoding="utf-8"), f"builtin:{name}", base=p.parent)
    if Path(text_source).is_file():
        p = Path(text_source)
        try:
            text = p.read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as e:
            raise MapFormatError(p, f"cannot read: {e}") from None
        return parse_any(text, p)
    return load_scenario(source)


def builtin_names() -> list[str]:
    """The built-in scenarios, sorted.

    Examples
    --------
    >>> {"corridor-box", "u-trap", "crossing", "closed-door"} <= set(builtin_names())
    True
    """
    folder = Path(str(resources.files("navlab") / "data" / "scenarios"))
    return sorted(p.stem for p in folder.glob("*.yaml"))


def load_scenario(source: str | Path) -> Scenario:
    """A built-in scenario by name, or a scenario file.

    Raises
    ------
    MapFormatError
        A file that cannot be read, or a value at fault (file, line and key).
    InvalidOption
        A name that is neither a built-in scenario nor a file.
    """
    text_source = str(source)
    name = text_source.removeprefix("builtin:")
    if name in builtin_names() and not Path(text_source).is_file():
        p = builtin_path(name)
        return parse_scenario(p.read_text(encoding="utf-8"), f"builtin:{name}", base=p.parent)
    p = Path(text_source)
    if not p.exists():
        every = sorted((*builtin_names(), *car_builtin_names()))
        message = (f"{text_source}: no such scenario file or built-in scenario; "
                   f"built-in: {', '.join(every)}")
        if "/" not in name and "\\" not in name:  # a name, not a file's path
            message = with_suggestion(message, name, every)
        raise InvalidOption(message)
    try:
        text = p.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as e:
        raise MapFormatError(p, f"cannot read: {e}") from None
    return parse_scenario(text, p)


def load_moving(path: str | Path) -> tuple[MovingDisc, ...]:
    r"""Moving discs from a YAML file, in the syntax of a scenario's ``world.moving``.

    The file is a list of discs, a mapping with ``moving:`` (the list), or a whole
    scenario (its ``world.moving``). ``navlab plan -a sipp --moving FILE`` reads it. The
    discs move on known trajectories: one with a ``behaviour`` (it reacts) is refused.

    Raises
    ------
    MapFormatError
        The file, the line and the field at fault (``moving[1].speed: ...``).

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     f = Path(d) / "m.yaml"
    ...     _ = f.write_text("- {radius: 0.2, start: [1, 1], velocity: [0.5, 0]}\n"
    ...                      "- {radius: 0.2, waypoints: [[0, 0], [2, 0]], speed: -1}\n")
    ...     load_moving(f)
    Traceback (most recent call last):
    ...
    navlab.core.errors.MapFormatError: .../m.yaml:2: moving[1].speed: must be a number > 0, got -1
    """
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as e:
        raise MapFormatError(p, f"cannot read: {e}") from None
    doc = _Doc(text, str(p))
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        raise MapFormatError(p, f"not valid YAML: {getattr(e, 'problem', e)}",
                             line=mark.line + 1 if mark is not None else None) from None
    key = "moving"
    if isinstance(data, list):
        doc.lines = {f"moving{k}": v for k, v in doc.lines.items()}
        items: Any = data
    elif isinstance(data, dict) and "moving" in data:
        items = data["moving"]
    elif isinstance(data, dict) and isinstance(data.get("world"), dict):
        key, items = "world.moving", data["world"].get("moving") or []
    else:
        raise MapFormatError(p, "expected a list of moving discs (a scenario's world.moving), "
                             "a mapping with moving:, or a scenario", line=1)
    if not isinstance(items, list):
        raise doc.error(key, "must be a list of moving discs")
    discs = tuple(_field(doc, f"{key}[{i}]", _moving, it) for i, it in enumerate(items))
    for i, d in enumerate(discs):
        if not isinstance(d, MovingDisc):
            raise doc.error(f"{key}[{i}].behaviour", "a disc that reacts has no trajectory "
                            "known in advance; give its waypoints or velocity alone")
    return discs
