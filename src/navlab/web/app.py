"""The playground's web app: one page and a JSON API over :mod:`navlab.web.service`.

``navlab serve`` runs :func:`create_app` on uvicorn. The page (``static/``: plain HTML,
JavaScript modules and a canvas; every file served from here, no CDN, no build step)
calls the API; the API's schema is at ``/openapi.json`` and browsable at ``/docs``.

Planning runs off the event loop in worker threads (as many as the machine has cores;
the compiled kernels release the GIL), so one slow request never stalls the others.
Every request is bounded (:class:`~navlab.web.service.Limits`): body size (413), grid
size (413 naming ``grid``), search effort (a budget: a search cut off answers its
``expansion_limit`` or ``time_limit`` status, never a hung worker). Malformed JSON and
wrong types answer 422 naming the field (FastAPI's validation; a NaN or an infinity
given is echoed as text); a value the library refuses (a start on an obstacle, an
unknown planner, a footprint that does not read) answers 422 naming the field too.
The API never reads a path on the server's disk from the client: uploads are parsed in
memory.
"""

from __future__ import annotations

import math
import os
from importlib import resources
from typing import Annotated, Any, Literal

from fastapi import FastAPI, File, Request, UploadFile
from fastapi.encoders import jsonable_encoder
from fastapi.exceptions import RequestValidationError
from fastapi.responses import FileResponse, JSONResponse
from fastapi.staticfiles import StaticFiles
from pydantic import BaseModel, ConfigDict, Field

from navlab.core.errors import NavlabError
from navlab.web import service
from navlab.web.service import FieldError, Limits
from navlab.web.sessions import SimSessions

__all__ = ["create_app"]

Cell = Annotated[list[Annotated[int, Field(ge=0)]], Field(min_length=2, max_length=2)]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")


class SearchOptions(_Strict):
    """The planner options of the command line (``navlab plan --help``)."""

    heuristic: (Literal["auto", "zero", "manhattan", "chebyshev", "octile", "euclidean"]
                | None) = None
    weight: Annotated[float, Field(ge=1.0, le=1e6)] | None = None
    connectivity: Literal[4, 8] = 8
    diagonal_cost: Annotated[float, Field(gt=0.0, le=1e6)] = 2.0 ** 0.5
    corner_cutting: bool = False
    tie_break: Literal["auto", "lifo", "depth", "none"] | None = None
    seed: Annotated[int, Field(ge=0)] | None = None
    iterations: Annotated[int, Field(ge=1, le=10_000_000)] | None = None
    max_expansions: Annotated[int, Field(ge=0)] | None = None
    time_limit: Annotated[float, Field(gt=0.0)] | None = None
    record: bool = True


Heading = Annotated[float, Field(strict=True, allow_inf_nan=False, ge=-1e6, le=1e6)]


class PoseOptions(SearchOptions):
    """The (x, y, theta) planners' options (``hybrid-astar``, ``lattice``; family ``pose``).

    Headings in degrees, counter-clockwise as the map is drawn (0 faces the last
    column, 90 the first row); lengths in cells. A grid planner ignores them (``plan``
    says so in a note); a bad value is a 422 naming the field whatever the planner.
    """

    start_heading_deg: Heading | None = Field(
        None, description="the start's heading (default: facing the goal)")
    goal_heading_deg: Heading | None = Field(
        None, description="the goal's heading (null: any heading)")
    kinematics: Literal["car", "car-forward", "diff"] | None = Field(
        None, description="car: forward and reverse; car-forward; diff: turns on the spot "
        "(default car)")
    min_turn_radius: Annotated[float, Field(strict=True, allow_inf_nan=False, ge=0.0)] | None = (
        Field(None, description="the least turning radius, cells (null: the planner's auto)"))
    footprint: Annotated[str, Field(min_length=1, max_length=1000)] | None = Field(
        None, description="disc:R | rect:LENGTH,WIDTH[,X_OFFSET] | polygon:X1,Y1;X2,Y2;... "
        "(cells, x forward, y left; default a point)")


class PlanRequest(PoseOptions):
    """``POST /api/plan``."""

    grid: Annotated[list[str], Field(min_length=1)]
    start: Cell
    goal: Cell
    algorithm: str = "astar"
    radius: Annotated[float, Field(ge=0.0, le=100.0)] = 0.0
    resolution: Annotated[float, Field(gt=0.0, le=100.0)] | None = None
    objective: Literal["shortest", "balanced", "safest"] | None = None
    safety_weight: Annotated[float, Field(ge=0.0, le=1e6)] | None = None


class CompareRequest(PoseOptions):
    """``POST /api/compare``."""

    grid: Annotated[list[str], Field(min_length=1)]
    start: Cell
    goal: Cell
    algorithms: list[str] | None = None


class SimulateRequest(_Strict):
    """``POST /api/simulate``: a robot on the drawn map (cells; metres where named ``_m``)."""

    grid: Annotated[list[str], Field(min_length=1)]
    start: Cell
    goal: Cell
    hidden: Annotated[list[Cell], Field(max_length=512 * 512)] = []
    resolution: Annotated[float, Field(gt=0.0, le=10.0)] = 0.1
    radius: Annotated[float, Field(ge=0.0, le=10.0)] | None = None
    kind: Literal["diff-drive", "holonomic"] = "diff-drive"
    max_speed: Annotated[float, Field(gt=0.0, le=20.0)] | None = None
    max_omega: Annotated[float, Field(gt=0.0, le=50.0)] | None = None
    heading_deg: float | None = None
    controller: str = "dwa"
    controller_params: dict[str, Any] = {}
    planner: str = "astar"
    replanner: Literal["scratch", "dstar-lite", "lpastar"] = "scratch"
    objective: Literal["shortest", "balanced", "safest"] = "shortest"
    margin: Annotated[float, Field(ge=0.0, le=10.0)] | None = None
    beams: Annotated[int, Field(ge=1, le=2048)] = 180
    max_range: Annotated[float, Field(gt=0.0, le=1000.0)] = 4.0
    noise_std: Annotated[float, Field(ge=0.0, le=10.0)] = 0.01
    time_limit: Annotated[float, Field(gt=0.0, le=3600.0)] = 120.0
    seed: Annotated[int, Field(ge=0)] = 0


class CellChange(_Strict):
    """One cell of the truth changed while the robot drives."""

    cell: Cell
    blocked: bool = True


class StepRequest(_Strict):
    """``POST /api/simulate/{id}/step``."""

    steps: Annotated[int, Field(ge=1)] = 1
    changes: Annotated[list[CellChange], Field(max_length=512 * 512)] = []


def _static_dir() -> str:
    return str(resources.files("navlab") / "web" / "static")


def create_app(limits: Limits | None = None, *, workers: int | None = None) -> Any:
    """The FastAPI application.

    Parameters
    ----------
    limits : Limits, optional
        What one request may ask for (default :class:`Limits()`).
    workers : int, optional
        Planning threads (default: the machine's cores).
    """
    import anyio

    lim = limits or Limits()
    pool = anyio.CapacityLimiter(workers or os.cpu_count() or 1)
    app = FastAPI(title="navlab playground", version=_version(),
                  description="Draw a map, run navlab's planners on it, compare them.")
    app.state.limits = lim

    async def run(fn: Any, *args: Any) -> Any:
        return await anyio.to_thread.run_sync(fn, *args, limiter=pool)

    @app.middleware("http")
    async def limit_body(request: Request, call_next: Any) -> Any:
        size = request.headers.get("content-length")
        if size is not None and size.isdigit() and int(size) > lim.max_body_bytes:
            return JSONResponse(status_code=413, content={"detail": [{
                "loc": ["body"], "type": "too_large",
                "msg": f"request body of {size} bytes: at most {lim.max_body_bytes}"}]})
        return await call_next(request)

    @app.exception_handler(RequestValidationError)
    async def invalid_request(request: Request, exc: RequestValidationError) -> Any:
        # FastAPI's own answer, but a NaN or an infinity given (JSON's extensions, which
        # the parser reads) is echoed as text: the strict JSON encoder refuses them
        return JSONResponse(status_code=422,
                            content={"detail": _finite(jsonable_encoder(exc.errors()))})

    @app.exception_handler(FieldError)
    async def field_error(request: Request, exc: FieldError) -> Any:
        return JSONResponse(status_code=exc.status, content={"detail": [{
            "loc": ["body", exc.field], "type": "value_error", "msg": exc.message}]})

    @app.exception_handler(NavlabError)
    async def navlab_error(request: Request, exc: NavlabError) -> Any:
        return JSONResponse(status_code=422, content={"detail": [{
            "loc": ["body"], "type": "value_error", "msg": str(exc)}]})

    @app.get("/", include_in_schema=False)
    async def index() -> Any:
        return FileResponse(os.path.join(_static_dir(), "index.html"))

    app.mount("/static", StaticFiles(directory=_static_dir()), name="static")

    @app.get("/api/planners", summary="The registered planners")
    async def get_planners() -> list[dict[str, Any]]:
        return service.planners()

    @app.get("/api/maps", summary="The built-in maps")
    async def get_maps() -> list[dict[str, Any]]:
        return await run(service.builtin_maps)

    @app.get("/api/maps/{name}", summary="One built-in map: rows, start, goal")
    async def get_map(name: str) -> dict[str, Any]:
        return await run(service.load_builtin, name)

    @app.post("/api/plan", summary="Plan with one planner (the CLI's JSON + expansion_order)")
    async def post_plan(req: PlanRequest) -> dict[str, Any]:
        return await run(service.plan_request, req.model_dump(), lim)

    @app.post("/api/compare", summary="Several planners on one problem")
    async def post_compare(req: CompareRequest) -> dict[str, Any]:
        return await run(service.compare_request, req.model_dump(), lim)

    @app.post("/api/upload", summary="Parse a map file (MovingAI .map, ASCII .txt, image)")
    async def post_upload(file: Annotated[UploadFile, File()]) -> dict[str, Any]:
        data = await file.read(lim.max_body_bytes + 1)
        return await run(service.parse_upload, file.filename or "upload", data, lim)

    sessions = SimSessions(lim)
    app.state.sessions = sessions

    @app.get("/api/controllers", summary="The local controllers (the simulator's)")
    async def get_controllers() -> list[dict[str, Any]]:
        return await run(service.controllers)

    @app.post("/api/simulate", summary="Start a simulator session on a drawn map")
    async def post_simulate(req: SimulateRequest) -> dict[str, Any]:
        return await run(sessions.create, req.model_dump())

    @app.post("/api/simulate/{session}/step",
              summary="Change cells of the truth, then advance some control periods")
    async def post_step(session: str, req: StepRequest) -> dict[str, Any]:
        return await run(sessions.step, session, req.model_dump())

    @app.delete("/api/simulate/{session}", summary="End a simulator session")
    async def delete_session(session: str) -> dict[str, Any]:
        return sessions.delete(session)

    @app.get("/api/limits", summary="What one request may ask for")
    async def get_limits() -> dict[str, Any]:
        from dataclasses import asdict

        return asdict(lim)

    return app


def _finite(value: Any) -> Any:
    """``value`` with every non-finite float replaced by its text (``nan``, ``inf``)."""
    if isinstance(value, float) and not math.isfinite(value):
        return str(value)
    if isinstance(value, dict):
        return {k: _finite(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_finite(v) for v in value]
    return value


def _version() -> str:
    from navlab.core.version import __version__

    return __version__
