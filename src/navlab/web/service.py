"""What the playground's API does, as plain functions over the library (no HTTP here).

The web app (:mod:`navlab.web.app`) validates a request, calls one of these in a worker
thread, and returns its dict as JSON. Every planner runs through the same calls as the
command line (:func:`navlab.plan`, :func:`navlab.compare`, :func:`navlab.plan_robot`);
nothing here reimplements a planner. Errors are :class:`FieldError` (a 422 naming the
request field) or the library's own :class:`~navlab.core.errors.NavlabError`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from navlab.core.errors import InvalidOption, NavlabError
from navlab.core.grid import GridMap

__all__ = [
    "FieldError",
    "Limits",
    "builtin_maps",
    "compare_request",
    "controllers",
    "grid_from_rows",
    "grid_to_rows",
    "load_builtin",
    "parse_upload",
    "plan_request",
    "planners",
]


class FieldError(NavlabError):
    """Bad input in one field of a request (the API answers 422 naming it)."""

    def __init__(self, field: str, message: str, status: int = 422) -> None:
        self.field = field
        self.status = status
        super().__init__(f"{field}: {message}")
        self.message = message


@dataclass(frozen=True)
class Limits:
    """What one request may ask for.

    Attributes
    ----------
    max_side, max_cells : int
        Largest grid side and area.
    max_body_bytes : int
        Largest request body (JSON or upload).
    max_expansions : int
        Budget of every search (a request may ask for less).
    max_time_s : float
        Time budget of every search, and of every simulation request.
    max_compare : int
        Planners in one comparison.
    max_sessions : int
        Simulations kept at once (the oldest idle one goes first).
    max_sim_steps : int
        Control steps per simulation request.
    session_idle_s : float
        Seconds after which an unused simulation is dropped.
    max_turn_radius : float
        Largest ``min_turn_radius`` of an (x, y, theta) plan, cells (the lattice builds
        and keeps a control set per radius, its time growing with the radius squared).
    max_footprint_corners : int
        Corners of a ``polygon:`` footprint at most.
    """

    max_side: int = 512
    max_cells: int = 512 * 512
    max_body_bytes: int = 4 * 1024 * 1024
    max_expansions: int = 2_000_000
    max_time_s: float = 10.0
    max_compare: int = 24
    max_sessions: int = 16
    max_sim_steps: int = 100
    session_idle_s: float = 600.0
    max_turn_radius: float = 50.0
    max_footprint_corners: int = 64


# ------------------------------------------------------------------ grids
def grid_from_rows(rows: Sequence[str], limits: Limits, *, resolution: float | None = None,
                   field: str = "grid") -> GridMap:
    """A map from rows of ``.`` (free) and ``#`` (blocked).

    Examples
    --------
    >>> grid_from_rows(["..#", "..."], Limits()).occupancy.astype(int).tolist()
    [[0, 0, 1], [0, 0, 0]]
    >>> grid_from_rows(["..#", ".."], Limits())
    Traceback (most recent call last):
    ...
    navlab.web.service.FieldError: grid: row 1 has 2 cells, row 0 has 3 (every row the same width)
    """
    if not rows:
        raise FieldError(field, "no rows")
    width = len(rows[0])
    if width == 0:
        raise FieldError(field, "row 0 is empty")
    if len(rows) > limits.max_side or width > limits.max_side:
        raise FieldError(field, f"{width}x{len(rows)} cells: at most {limits.max_side} a side",
                         status=413)
    if len(rows) * width > limits.max_cells:
        raise FieldError(field, f"{width * len(rows)} cells: at most {limits.max_cells}",
                         status=413)
    for i, r in enumerate(rows):
        if len(r) != width:
            raise FieldError(field, f"row {i} has {len(r)} cells, row 0 has {width} "
                             "(every row the same width)")
    text = "".join(rows)
    bad = set(text) - {".", "#"}
    if bad:
        c = sorted(bad)[0]
        k = text.index(c)
        raise FieldError(field, f"row {k // width}, column {k % width}: {c!r} is neither "
                         "'.' (free) nor '#' (blocked)")
    occ = (np.frombuffer(text.encode("ascii"), dtype=np.uint8) == ord("#")).reshape(
        len(rows), width)
    return GridMap(occ, resolution=resolution)


def grid_to_rows(occupancy: np.ndarray) -> list[str]:
    """Rows of ``.`` and ``#`` for a boolean ``[row, col]`` array.

    Examples
    --------
    >>> grid_to_rows(np.array([[0, 1], [0, 0]], bool))
    ['.#', '..']
    """
    lut = np.array([ord("."), ord("#")], dtype=np.uint8)
    raw = lut[np.asarray(occupancy, dtype=bool).astype(np.uint8)]
    return [bytes(r).decode("ascii") for r in raw]


def _cell(value: Sequence[int], field: str, grid: GridMap) -> tuple[int, int]:
    x, y = int(value[0]), int(value[1])
    if not grid.in_bounds((x, y)):
        raise FieldError(field, f"cell {x},{y} is outside the {grid.width}x{grid.height} grid")
    if not grid.is_free((x, y)):
        raise FieldError(field, f"cell {x},{y} is on an obstacle")
    return x, y


def _budget(req: dict[str, Any], limits: Limits) -> dict[str, Any]:
    me = req.get("max_expansions")
    tl = req.get("time_limit")
    return {
        "max_expansions": limits.max_expansions if me is None else min(int(me),
                                                                      limits.max_expansions),
        "time_limit": limits.max_time_s if tl is None else min(float(tl), limits.max_time_s),
    }


_SEARCH_KEYS = ("heuristic", "weight", "connectivity", "diagonal_cost", "corner_cutting",
                "tie_break", "seed", "iterations")


def _options(req: dict[str, Any]) -> dict[str, Any]:
    opts = {k: req[k] for k in _SEARCH_KEYS if req.get(k) is not None}
    opts.update(req.get("options") or {})
    return opts


def _result_dict(result: Any, include_order: bool) -> dict[str, Any]:
    d: dict[str, Any] = result.to_dict(include_order=include_order)
    if include_order:
        d.setdefault("expansion_order", [])
    if "start_pose" in (d.get("options") or {}):
        _add_pose_drawing(d)
    return d


# ------------------------------------------------------------------ (x, y, theta)
#: The request's fields for the (x, y, theta) planners (family ``pose``).
POSE_FIELDS = ("start_heading_deg", "goal_heading_deg", "kinematics", "min_turn_radius",
               "footprint")


def _is_pose_planner(name: str) -> bool:
    from navlab.planners import registry

    try:
        spec = registry.get(name)
    except NavlabError as e:
        raise FieldError("algorithm", str(e)) from None
    return "start_pose" in spec.options


def _footprint(text: str, limits: Limits) -> str:
    """The footprint's text, checked (``footprint`` names the field), as the library writes it."""
    from navlab.geometry.footprint import Footprint

    try:
        fp = Footprint.parse(text)
    except NavlabError as e:
        raise FieldError("footprint", str(e)) from None
    if len(fp.vertices) > limits.max_footprint_corners:
        raise FieldError("footprint", f"{len(fp.vertices)} corners: at most "
                         f"{limits.max_footprint_corners}")
    return fp.spec


def _pose_options(req: dict[str, Any], start: tuple[int, int], goal: tuple[int, int],
                  limits: Limits) -> dict[str, Any]:
    """The pose planners' options from the request's fields (degrees -> radians, cells).

    A start heading gives ``start_pose`` (none: the planner's default, facing the goal);
    a goal heading gives ``goal_pose``, ``null`` any heading at the goal.
    """
    opts: dict[str, Any] = {}
    sh, gh = req.get("start_heading_deg"), req.get("goal_heading_deg")
    if sh is not None:
        opts["start_pose"] = (float(start[0]), float(start[1]), math.radians(float(sh)))
    opts["goal_pose"] = (float(goal[0]), float(goal[1]),
                         None if gh is None else math.radians(float(gh)))
    if req.get("kinematics") is not None:
        opts["kinematics"] = req["kinematics"]
    radius = req.get("min_turn_radius")
    if radius is not None:
        radius = float(radius)
        if not math.isfinite(radius) or radius < 0:
            raise FieldError("min_turn_radius", f"must be a number >= 0 (cells); got {radius}")
        if radius > limits.max_turn_radius:
            raise FieldError("min_turn_radius", f"{radius:g} cells: at most "
                             f"{limits.max_turn_radius:g}")
        if radius == 0 and (req.get("kinematics") or "car") != "diff":
            raise FieldError("min_turn_radius", "0 is for kinematics diff only (turns on the "
                             "spot); a car needs a radius > 0")
        opts["min_turn_radius"] = radius
    if req.get("footprint") is not None:
        opts["footprint"] = _footprint(str(req["footprint"]), limits)
    return opts


def _with_pose_fields(req: dict[str, Any], algorithm: str | None, start: tuple[int, int],
                      goal: tuple[int, int], limits: Limits) -> tuple[dict[str, Any], str | None]:
    """The pose options to pass (checked whatever the planner), and a note for a grid planner.

    ``algorithm`` ``None``: a comparison (the options go to every planner; those that
    do not take them ignore them silently, as every option in a comparison).
    """
    given = [k for k in POSE_FIELDS if req.get(k) is not None]
    if not given:
        return {}, None
    opts = _pose_options(req, start, goal, limits)
    if algorithm is None or _is_pose_planner(algorithm):
        return opts, None
    from navlab.planners import registry

    pose = [s.name for s in registry.specs() if "start_pose" in s.options]
    return {}, (f"{algorithm} plans cells, not poses: {', '.join(given)} ignored (the "
                f"(x, y, theta) planners take them: {', '.join(pose)})")


def _add_pose_drawing(d: dict[str, Any]) -> None:
    """What the page needs to draw an (x, y, theta) result, besides its poses.

    ``footprint_shape``: the footprint once, in the robot's frame (cells, ``x`` forward,
    ``y`` left): ``kind``, ``radius`` (a disc's), ``vertices`` (a polygon's,
    counter-clockwise); ``outline_indices``: the poses whose outline the picture draws
    (the first, the last, every cusp, about a footprint length apart between: the same
    as ``navlab plan --plot``).
    """
    from navlab.geometry.footprint import Footprint

    for k, empty in (("poses", []), ("directions", []), ("cusps", []),
                     ("min_turn_radius", None), ("arc_length", None)):
        if d.get(k) is None:
            d[k] = empty
    try:
        fp = Footprint.parse(d["options"].get("footprint") or "disc:0")
    except NavlabError:
        d["footprint_shape"], d["outline_indices"] = None, []
        return
    d["footprint_shape"] = {"spec": fp.spec, "kind": fp.kind, "radius": fp.radius,
                            "vertices": fp.vertices.tolist()}
    if d["poses"]:
        from navlab.viz.plot import outline_indices

        cusps = [c for c in d["cusps"] if 0 < c < len(d["poses"]) - 1]
        d["outline_indices"] = outline_indices(np.asarray(d["poses"]), cusps, fp)
    else:
        d["outline_indices"] = []


def _run_option_error(fn: Any, *args: Any, **kw: Any) -> Any:
    """Run a library call; an error about an option is a 422 naming that option."""
    from navlab.core.errors import GoalInvalid, StartInvalid, UnknownAlgorithm

    try:
        return fn(*args, **kw)
    except UnknownAlgorithm as e:
        raise FieldError("algorithm", str(e)) from None
    except StartInvalid as e:
        raise FieldError("start", str(e)) from None
    except GoalInvalid as e:
        raise FieldError("goal", str(e)) from None
    except InvalidOption as e:
        msg = str(e)
        head = msg.split(":")[0]
        pose = next((f for k, f in _POSE_ERRORS if k in head or msg.startswith(k)), None)
        field = pose or next((k for k in (*_SEARCH_KEYS, "radius", "objective",
                                          "safety_weight", "resolution", "max_expansions",
                                          "time_limit")
                              if k in head or msg.startswith(k)), "options")
        raise FieldError(field, msg) from None


#: The pose planners' option names in their errors, and the request field each names.
_POSE_ERRORS = (("min_turn_radius", "min_turn_radius"), ("footprint", "footprint"),
                ("kinematics", "kinematics"), ("start_pose", "start_heading_deg"),
                ("start_heading", "start_heading_deg"), ("goal_pose", "goal_heading_deg"),
                ("goal_heading", "goal_heading_deg"))


# ------------------------------------------------------------------ planning
def plan_request(req: dict[str, Any], limits: Limits) -> dict[str, Any]:
    """``POST /api/plan``: the CLI's JSON for one planner, with ``expansion_order``.

    With ``radius`` > 0 (metres; the grid's ``resolution`` defaults to 0.1 m), the
    plan is the robot's (:func:`navlab.plan_robot`, ``objective``), and the answer adds
    ``cspace``: rows with ``#`` obstacles, ``+`` cells the radius rules out, ``.`` free.

    For an (x, y, theta) planner (``hybrid-astar``, ``lattice``), ``start_heading_deg``,
    ``goal_heading_deg`` (degrees counter-clockwise as drawn; a goal's ``None``: any
    heading), ``kinematics``, ``min_turn_radius`` (cells) and ``footprint`` (text) are
    its options; the answer has ``poses``, ``directions``, ``cusps``, the path's
    ``min_turn_radius`` and ``arc_length``, the footprint once (``footprint_shape``) and
    the poses to draw it at (``outline_indices``). A grid planner ignores them with a
    note (as it ignores any option it does not take); bad values are a 422 naming the
    field whatever the planner.

    Examples
    --------
    >>> d = plan_request({"grid": ["....", ".##.", "...."], "start": [0, 0], "goal": [3, 2],
    ...                   "algorithm": "astar"}, Limits())
    >>> d["found"], round(d["cost"], 4), d["path"][0], d["path"][-1], len(d["expansion_order"]) > 0
    (True, 5.0, [0, 0], [3, 2], True)
    """
    from navlab.planners.api import plan

    radius = float(req.get("radius") or 0.0)
    res = req.get("resolution")
    grid = grid_from_rows(req["grid"], limits,
                          resolution=float(res) if res is not None else (0.1 if radius else None))
    start, goal = _cell(req["start"], "start", grid), _cell(req["goal"], "goal", grid)
    record = bool(req.get("record", True))
    algo = req.get("algorithm") or "astar"
    opts = _options(req)
    pose_opts, pose_note = _with_pose_fields(req, algo, start, goal, limits)
    opts.update(pose_opts)
    budget = _budget(req, limits)
    if radius > 0 or req.get("objective") not in (None, "shortest"):
        from navlab.cspace import CSpace
        from navlab.planners.objectives import plan_in_space

        space = _run_option_error(CSpace, grid, radius)
        rp = _run_option_error(
            plan_in_space, space, start, goal, objective=req.get("objective") or "shortest",
            safety_weight=req.get("safety_weight"), algorithm=algo, record=record,
            **budget, **opts)
        d = _result_dict(rp.result, record)
        robot = rp.to_dict()
        for k in ("objective", "radius_m", "path_xy", "length_m", "min_clearance_m",
                  "mean_clearance_m", "bottleneck_m", "reason"):
            d[k] = robot.get(k)
        cs = np.full(grid.shape, ord("."), dtype=np.uint8)
        cs[space.inflated.occupancy] = ord("+")
        cs[grid.occupancy] = ord("#")
        d["cspace"] = [bytes(r).decode("ascii") for r in cs]
        return _noted(d, pose_note)
    result = _run_option_error(plan, grid, start, goal, algo, record=record, **budget, **opts)
    return _noted(_result_dict(result, record), pose_note)


def _noted(d: dict[str, Any], note: str | None) -> dict[str, Any]:
    if note:
        d["notes"] = [*(d.get("notes") or []), note]
    return d


def compare_request(req: dict[str, Any], limits: Limits) -> dict[str, Any]:
    """``POST /api/compare``: several planners on one problem, as ``compare --json``."""
    from navlab.planners import registry
    from navlab.planners.api import compare

    grid = grid_from_rows(req["grid"], limits)
    start, goal = _cell(req["start"], "start", grid), _cell(req["goal"], "goal", grid)
    names = req.get("algorithms")
    if names is not None:
        if not names:
            raise FieldError("algorithms", "give at least one planner")
        if len(names) > limits.max_compare:
            raise FieldError("algorithms", f"{len(names)} planners: at most "
                             f"{limits.max_compare} in one comparison")
        for n in names:
            try:
                registry.get(n)
            except NavlabError as e:
                raise FieldError("algorithms", str(e)) from None
    budget = _budget(req, limits)
    from navlab.core.budget import Budget

    b = Budget(max_expansions=budget["max_expansions"], time_limit=budget["time_limit"])
    record = bool(req.get("record", True))
    opts = _options(req)
    opts.update(_with_pose_fields(req, None, start, goal, limits)[0])
    results = _run_option_error(compare, grid, start, goal, names, budget=b, record=record,
                                **opts)
    return {"start": list(start), "goal": list(goal), "width": grid.width,
            "height": grid.height, "results": [_result_dict(r, record) for r in results]}


def planners() -> list[dict[str, Any]]:
    """``GET /api/planners``: the registry, as ``navlab planners --json``."""
    from navlab.planners import registry

    return [{"name": s.name, "family": s.family, "complete": s.complete,
             "optimal": s.optimality, "options": dict(s.options), "summary": s.summary}
            for s in registry.specs()]


def controllers() -> list[dict[str, Any]]:
    """``GET /api/controllers``: the local controllers, their parameters and defaults."""
    from navlab.local import registry

    out = []
    for name in registry.names():
        cls = registry.get(name)
        out.append({"name": name, "summary": cls.summary,
                    "params": {k: (v if isinstance(v, (int, float, str, bool)) or v is None
                                   else str(v)) for k, v in dict(cls.defaults).items()},
                    "choices": {k: list(v) for k, v in dict(cls.choices).items()}})
    return out


# ------------------------------------------------------------------ maps
def builtin_maps() -> list[dict[str, Any]]:
    """``GET /api/maps``: the built-in maps (name, title, size)."""
    from navlab.sim.scenario import builtin_names

    out = []
    for name in (*_BUILTIN, *builtin_names()):
        m = load_builtin(name)
        out.append({"name": name, "title": m["title"], "width": m["width"],
                    "height": m["height"]})
    return out


_BUILTIN = ("study-1", "study-2", "arena", "room")  # and the simulator's scenarios


def load_builtin(name: str) -> dict[str, Any]:
    """``GET /api/maps/{name}``: a built-in map with a start and a goal.

    Robot maps give their resolution; the simulator's maps also the true world.
    """
    from navlab.io import builtin

    if name in ("study-1", "study-2"):
        st = builtin.study_scenarios()[int(name[-1]) - 1]
        return {"name": name, "title": f"comparison study, {st.name}",
                "grid": grid_to_rows(st.grid.occupancy), "width": st.grid.width,
                "height": st.grid.height, "start": list(st.start), "goal": list(st.goal),
                "resolution": None, "model": {"diagonal_cost": 1.0, "corner_cutting": True}}
    if name == "arena":
        grid, rows = builtin.movingai_arena()
        last = rows[-1]
        return {"name": name, "title": "MovingAI arena.map (Dragon Age: Origins)",
                "grid": grid_to_rows(grid.occupancy), "width": grid.width,
                "height": grid.height, "start": list(last.start), "goal": list(last.goal),
                "resolution": None, "optimal": last.optimal}
    if name == "room":
        sc = builtin.arena_room()
        g = sc.grid
        s = g.world_to_cell(sc.start_xy).tolist()
        t = g.world_to_cell(sc.goal_xy).tolist()
        return {"name": name, "title": "robot room: 3 m, a 0.5 m block in the middle",
                "grid": grid_to_rows(g.occupancy), "width": g.width, "height": g.height,
                "start": s, "goal": t, "resolution": g.resolution, "radius": sc.radius}
    from navlab.sim.scenario import builtin_names, load_scenario

    if name in builtin_names():
        sim = load_scenario(name)
        g = sim.known
        world = sim.world()
        return {"name": name, "title": sim.description.split(". ")[0].rstrip(".") + ".",
                "grid": grid_to_rows(g.occupancy), "width": g.width, "height": g.height,
                "start": list(world.frame.cell_of(*sim.start)),
                "goal": list(world.frame.cell_of(*sim.goal)), "resolution": g.resolution,
                "radius": sim.robot.radius,
                "truth": grid_to_rows(world.true.occupancy)}
    raise FieldError("name", f"unknown built-in map {name!r}; choose one of "
                     f"{', '.join((*_BUILTIN, *builtin_names()))}", status=404)


def parse_upload(filename: str, data: bytes, limits: Limits) -> dict[str, Any]:
    """``POST /api/upload``: a MovingAI ``.map``, an ASCII ``.txt``, or an image.

    Parsed in memory with the command line's readers (and their errors, naming the
    line).
    """
    from navlab.io.ascii import parse_ascii_with_markers
    from navlab.io.image import parse_image
    from navlab.io.movingai import parse_movingai

    if len(data) > limits.max_body_bytes:
        raise FieldError("file", f"{len(data)} bytes: at most {limits.max_body_bytes}",
                         status=413)
    name = (filename or "upload").rsplit("/", 1)[-1]
    suffix = ("." + name.rsplit(".", 1)[-1].lower()) if "." in name else ""
    start = goal = None
    try:
        if suffix == ".map":
            grid = parse_movingai(_text(data, name), name)
        elif suffix in (".txt", ".ascii"):
            grid, start, goal = parse_ascii_with_markers(_text(data, name), name)
        elif suffix in (".png", ".pgm", ".bmp", ".jpg", ".jpeg"):
            grid = parse_image(data, name)
        else:
            raise FieldError("file", f"{name}: use a MovingAI .map, an ASCII .txt or an image "
                             "(.png, .pgm, .bmp, .jpg)")
    except FieldError:
        raise
    except NavlabError as e:
        raise FieldError("file", str(e)) from None
    if grid.height > limits.max_side or grid.width > limits.max_side or (
            grid.width * grid.height > limits.max_cells):
        raise FieldError("file", f"{name}: {grid.width}x{grid.height} cells: at most "
                         f"{limits.max_side} a side and {limits.max_cells} cells", status=413)
    return {"name": name, "grid": grid_to_rows(grid.occupancy), "width": grid.width,
            "height": grid.height, "start": list(start) if start else None,
            "goal": list(goal) if goal else None}


def _text(data: bytes, name: str) -> str:
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        raise FieldError("file", f"{name}: not UTF-8 text") from None


def finite_or_none(v: float) -> float | None:
    """JSON has no infinity."""
    return float(v) if math.isfinite(v) else None
