"""What the (x, y, theta) planners share: the query's options, motions, collisions, results.

Frames. The planners move poses in a frame with ``Y = -y`` (``y`` the row coordinate),
so that the textbook motion equations hold (forward ``X += ds cos(theta)``, ``Y += ds
sin(theta)``, a left turn increases ``theta``) and the curves of :mod:`navlab.curves`
apply unchanged; the collision test and the results use cells (``y`` down the rows,
``theta`` counter-clockwise as drawn, :mod:`navlab.geometry.footprint`). Lengths are
the same in both.

A **motion** is a piece of constant curvature driven one way: ``(kappa, signed length)``
(``kappa`` 0 for a line, ``+-1 / R`` for an arc, ``nan`` for a turn on the spot, whose
"length" is then the signed angle). :func:`motion_poses` samples motions so that no point
of the footprint moves more than the check step between two samples, and
:meth:`PoseQuery.motions_collide` tests the samples with the footprint grown by half a
step (:mod:`navlab.geometry.footprint`): a motion passed free never touches an obstacle.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from navlab.core.errors import GoalInvalid, InvalidOption, StartInvalid
from navlab.core.jit import njit
from navlab.core.problem import Problem
from navlab.geometry.footprint import Footprint, poses_collide
from navlab.planners._continuous import check_choice, check_int, check_number
from navlab.planners.pose._kernels import sample_at, sample_count

__all__ = ["KINEMATICS", "PoseQuery", "motion_poses", "wrap"]

#: ``car``: forward and reverse, arcs no tighter than the radius (Reeds-Shepp);
#: ``car-forward``: forward only (Dubins); ``diff``: a differential drive, which may
#: also turn on the spot
KINEMATICS = ("car", "car-forward", "diff")

_TAU = 2.0 * math.pi


def wrap(a: float) -> float:
    """An angle in ``[-pi, pi)``."""
    return (a + math.pi) % _TAU - math.pi


@njit(cache=True)
def _sample(x: float, y: float, th: float, kappa: float, length: float,
            n: int) -> NDArray[np.float64]:
    """``n`` poses along one motion from ``(x, y, th)`` (Y-up frame), the start left out."""
    out = np.empty((n, 3))
    for k in range(1, n + 1):
        out[k - 1, 0], out[k - 1, 1], out[k - 1, 2] = sample_at(x, y, th, kappa, length, k, n)
    return out


def motion_poses(start: tuple[float, float, float], motions: list[tuple[float, float]],
                 step: float, rho: float) -> NDArray[np.float64]:
    """Poses along ``motions`` from ``start`` (Y-up frame), the start left out.

    Consecutive poses are at most ``step`` apart for every point of a footprint of
    circumscribed radius ``rho`` (``|ds| + rho |dtheta| <= step``), and at most ``step``
    apart in position.
    """
    x, y, th = start
    parts = []
    for kappa, length in motions:
        if length == 0.0:
            continue
        # at most ``step`` for any point of the footprint, and at most 22.5 degrees
        n = sample_count(kappa, length, step, rho)
        p = _sample(x, y, th, kappa, length, n)
        parts.append(p)
        x, y, th = float(p[-1, 0]), float(p[-1, 1]), float(p[-1, 2])
    if not parts:
        return np.zeros((0, 3))
    return np.concatenate(parts)


def _heading(value: Any, name: str) -> float | None:
    if value is None:
        return None
    return wrap(check_number(name, value, low=-math.inf, strict=True))


def _pose(value: Any, name: str) -> tuple[float, float, float | None] | None:
    """``(x, y, theta)``, theta in radians (``None``: any heading, for a goal)."""
    if value is None:
        return None
    try:
        x, y, th = value
        x, y = float(x), float(y)
        th = None if th is None else float(th)
    except (TypeError, ValueError):
        raise InvalidOption(f"{name} must be (x, y, theta) with theta in radians; "
                            f"got {value!r}") from None
    if not all(math.isfinite(v) for v in (x, y, 0.0 if th is None else th)):
        raise InvalidOption(f"{name} must be finite numbers; got {value!r}")
    return x, y, None if th is None else wrap(th)


@dataclass
class PoseQuery:
    """One (x, y, theta) query, its options checked, with its collision test.

    ``start`` and ``goal`` are in cells (``y`` down the rows, ``theta`` counter-clockwise
    as drawn); ``goal_heading_free`` when the goal's heading was not given (any will do).
    """

    problem: Problem
    start: tuple[float, float, float]
    goal: tuple[float, float, float]
    goal_heading_free: bool
    kinematics: str
    radius: float
    footprint: Footprint
    headings: int
    step: float
    blocked: NDArray[np.bool_]
    clear: NDArray[np.float64]
    checks: int = 0

    @classmethod
    def build(cls, problem: Problem, *, kinematics: str, min_turn_radius: Any,
              footprint: Any, headings: Any, start_heading: Any, goal_heading: Any,
              start_pose: Any, goal_pose: Any, check_step: Any) -> PoseQuery:
        """Check the options and the endpoints (one line naming what is wrong)."""
        from navlab.cspace.clearance import clearance_cells

        kin = check_choice("kinematics", kinematics, KINEMATICS)
        fp = Footprint.parse(footprint if footprint is not None else "disc:0")
        k = check_int("headings", headings, low=4)
        step = check_number("check_step", check_step, high=1.0)
        if min_turn_radius == "auto":
            radius = max(2.0, 1.5 * fp.circumscribed_radius)
        else:
            radius = check_number("min_turn_radius", min_turn_radius, strict=kin != "diff")
        sp, gp = _pose(start_pose, "start_pose"), _pose(goal_pose, "goal_pose")
        sh, gh = _heading(start_heading, "start_heading"), _heading(goal_heading,
                                                                    "goal_heading")
        sx, sy = (sp[0], sp[1]) if sp else (float(problem.start[0]), float(problem.start[1]))
        gx, gy = (gp[0], gp[1]) if gp else (float(problem.goal[0]), float(problem.goal[1]))
        if sp is not None and sp[2] is not None:
            s_th = sp[2]
        elif sh is not None:
            s_th = sh
        else:   # facing the goal (rows grow downwards)
            s_th = math.atan2(-(gy - sy), gx - sx) if (gx, gy) != (sx, sy) else 0.0
        g_given = gp[2] if gp is not None and gp[2] is not None else gh
        free = g_given is None
        g_th = s_th if g_given is None else g_given
        grid = problem.grid
        cache = grid._cache
        clear = cache.get("clearance_edge_wall")
        if clear is None:
            clear = cache["clearance_edge_wall"] = clearance_cells(grid, edge_is_wall=True)
        q = cls(problem, (sx, sy, s_th), (gx, gy, g_th), free, kin, float(radius), fp, k,
                step, np.ascontiguousarray(grid.occupancy), clear)
        for pose, err, role in ((q.start, StartInvalid, "start"), (q.goal, GoalInvalid, "goal")):
            if q.collides(np.array([pose]))[0]:
                if role == "goal" and free:
                    continue   # any heading may do: the search finds out
                cell = (round(pose[0]), round(pose[1]))
                exact = "" if cell == (pose[0], pose[1]) else f"(pose {pose[0]:g},{pose[1]:g}) "
                raise err(cell, f"{exact}facing {math.degrees(pose[2]):.4g} deg: the footprint "
                          f"{fp.spec} touches an obstacle or leaves the map")
        return q

    # -- frames -----------------------------------------------------------------------
    @staticmethod
    def up(p: tuple[float, float, float]) -> tuple[float, float, float]:
        """A cell pose in the Y-up frame of the motions (and back: it is its own inverse)."""
        return p[0], -p[1], p[2]

    @staticmethod
    def cells(poses_up: NDArray[np.float64]) -> NDArray[np.float64]:
        """Y-up poses as cell poses (a new array)."""
        out = np.array(poses_up, dtype=np.float64, copy=True)
        out[:, 1] = -out[:, 1]
        return out

    # -- collisions -------------------------------------------------------------------
    @property
    def rho(self) -> float:
        """The footprint's circumscribed radius (cells)."""
        return self.footprint.circumscribed_radius

    def collides(self, poses_cells: NDArray[np.float64], *, pad: float = 0.0,
                 first_only: bool = False) -> NDArray[np.bool_]:
        """Which cell poses collide (footprint grown by ``pad``)."""
        self.checks += len(poses_cells)
        return poses_collide(self.blocked, self.clear, self.footprint, poses_cells, pad=pad,
                             first_only=first_only)

    def samples_free(self, poses_up: NDArray[np.float64]) -> bool:
        """Whether motion samples (Y-up, a check step apart) are all free, padded by half."""
        if len(poses_up) == 0:
            return True
        return not bool(self.collides(self.cells(poses_up), pad=0.5 * self.step,
                                      first_only=True).any())


def pose_stats(q: PoseQuery, arc_length: float, min_radius: float,
               extra: dict[str, Any]) -> dict[str, Any]:
    """The (x, y, theta) planners' common ``stats``."""
    return {"kinematics": q.kinematics, "footprint": q.footprint.spec,
            "min_turn_radius": None if not math.isfinite(min_radius) else float(min_radius),
            "arc_length": float(arc_length), "collision_checks": int(q.checks), **extra}
