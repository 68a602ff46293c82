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
    return d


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
        field = next((k for k in (*_SEARCH_KEYS, "radius", "objective", "safety_weight",
                                  "resolution", "max_expansions", "time_limit")
                      if k in msg.split(":")[0] or msg.startswith(k)), "options")
        raise FieldError(field, msg) from None


# ------------------------------------------------------------------ planning
def plan_request(req: dict[str, Any], limits: Limits) -> dict[str, Any]:
    """``POST /api/plan``: the CLI's JSON for one planner, with ``expansion_order``.

    With ``radius`` > 0 (metres; the grid's ``resolution`` defaults to 0.1 m), the
    plan is the robot's (:func:`navlab.plan_robot`, ``objective``), and the answer adds
    ``cspace``: rows with ``#`` obstacles, ``+`` cells the radius rules out, ``.`` free.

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
        return d
    result = _run_option_error(plan, grid, start, goal, algo, record=record, **budget, **opts)
    return _result_dict(result, record)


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
    results = _run_option_error(compare, grid, start, goal, names, budget=b, record=record,
                                **_options(req))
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
