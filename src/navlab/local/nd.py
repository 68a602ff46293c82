r"""Nearness-Diagram navigation (Minguez and Montano 2004) as a controller (``--controller nd``).

ND divides the situations a robot can be in into five, by a decision table over the
scan, and has one action law for each. Each control period (world angles; sector
``i`` of ``sectors`` is centred at ``i * 2 pi / sectors``; ``R`` the robot's radius):

1. **Nearness diagram**: ``d_i``, the distance to the nearest return in sector
   ``i`` (``inf`` where none; it counts as ``max_range + 4 R``).
2. **Gaps**: a discontinuity between neighbouring sectors whose distances differ by
   more than ``2 R`` (the robot fits through); it *rises* towards the deeper side.
3. **Regions**: the runs of sectors between two gaps. A region with a gap rising
   into it is a valley; the selected region is the one whose rising gap ``s_rd``
   is closest to the goal's direction (``s_od`` is its other end). When the robot
   can slide straight to the goal (its disc meets no return on the way), the goal's
   direction is itself the gap. A gap is used only if the robot fits through it
   and can get there: from the obstacle point ``A`` on its near side to the nearest
   point ``B`` of the region (or of the obstacle beyond it) is more than ``2 R``, and
   the robot's disc slides in a straight line, past every point of the diagram, in
   the direction ``atan((R + d_s) / |A|)`` past ``A`` (at most half-way to ``B``)
   until it is abreast of ``A``. (The paper checks the selected
   region for a free path to the gap, its *free walking area*; this is a simpler
   check of the same kind.)
4. **The situation table**:

   ====================================================  ========
   criterion                                             situation
   ====================================================  ========
   low safety (a return within ``d_s`` of the robot's
   edge), on one side of the gap's direction only        LS1
   low safety, on both sides                             LS2
   high safety, the goal in the region (reachable
   straight)                                             HSGR
   high safety, the region wider than ``s_max`` sectors  HSWR
   high safety, a narrow region                          HSNR
   ====================================================  ========

5. **Action laws** (the direction of motion ``theta_sol``; ``sigma`` is +1 when the
   region lies counter-clockwise of ``s_rd``):

   * HSGR: the goal's direction.
   * HSWR: ``theta_rd + sigma s_max / 2`` sectors (into the region, past the edge).
   * HSNR: through the region's gap, in that direction past ``A`` (the paper takes
     the bisector of ``s_rd`` and ``s_od``; a narrow region can be bounded by a near
     and a far obstacle, whose bisector grazes the near one).
   * LS1: towards the gap past its edge by ``alpha = atan((R + d_s) / d_rd)``
     (``d_rd`` the distance of the gap's near side), turned away from the closest
     obstacle by ``gamma = (pi - |theta_obs - theta_gap|) (1 - c_obs / d_s)``
     (``c_obs`` its distance from the robot's edge): the closer and the more in front
     of the gap's direction, the harder (an obstacle straight behind, not at all; one
     within 10 degrees of straight ahead is passed on the region's side).
   * LS2: the bisector of the closest obstacles on either side of the gap's
     direction, turned towards the side with more room by
     ``(pi/4) (c_left - c_right) / d_s``.

Speed: the robot's ``speed`` in high safety, times ``c_obs / d_s`` in low safety; the
shared heading controller and safety guard (:mod:`navlab.local.reactive`) turn the
direction into a command. With no region the robot turns on the spot towards the
goal and flags ``blocked``.
"""

from __future__ import annotations

import math
from typing import Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from navlab.local.base import Controller, Observation
from navlab.local.reactive import LocalGoal, free_distance, scan_xy, steer
from navlab.local.registry import register
from navlab.robot.model import Command, State, wrap_angle

__all__ = ["SITUATIONS", "NearnessDiagram", "analyse", "nearness", "regions", "situation"]

_AHEAD = math.radians(10.0)   # an obstacle within this of the gap's direction is "ahead"

#: The situations of the table, in its order.
SITUATIONS = ("LS1", "LS2", "HSGR", "HSWR", "HSNR")


def nearness(px: NDArray[np.float64], py: NDArray[np.float64], x: float, y: float,
             n: int) -> NDArray[np.float64]:
    """Distance (m) to the nearest point in each of ``n`` world sectors (``inf`` if none).

    Examples
    --------
    >>> nearness(np.array([1.0, 2.0]), np.array([0.0, 0.0]), 0.0, 0.0, 4).tolist()
    [1.0, inf, inf, inf]
    """
    out = np.full(n, np.inf)
    if len(px) == 0:
        return out
    dx, dy = px - x, py - y
    d = np.hypot(dx, dy)
    s = np.rint(np.arctan2(dy, dx) / (2.0 * math.pi) * n).astype(np.int64) % n
    np.minimum.at(out, s, d)
    return out


def regions(depth: NDArray[np.float64], robot_radius: float) -> list[dict[str, Any]]:
    """The regions between gaps (see the module notes) of a nearness diagram.

    ``depth`` has ``inf`` replaced already. Each region: ``start`` and ``end``
    sectors (counter-clockwise, inclusive, possibly wrapping), ``width`` in sectors,
    and whether the gap at each end rises into it (``rise_start``, ``rise_end``).

    Examples
    --------
    An obstacle at 1 m over a quarter of the view, the rest open (10 m):

    >>> d = np.full(8, 10.0); d[2:4] = 1.0
    >>> [(r["start"], r["end"], r["rise_start"], r["rise_end"]) for r in regions(d, 0.2)]
    [(2, 3, False, False), (4, 1, True, True)]
    """
    n = len(depth)
    jump = np.roll(depth, -1) - depth          # between i and i + 1
    idx = np.nonzero(np.abs(jump) > 2.0 * robot_radius)[0]
    if len(idx) == 0:
        return [{"start": 0, "end": n - 1, "width": n, "rise_start": False, "rise_end": False}]
    out = []
    for k in range(len(idx)):
        a = (int(idx[k]) + 1) % n
        b = int(idx[(k + 1) % len(idx)])
        out.append({"start": a, "end": b, "width": (b - a) % n + 1,
                    "rise_start": bool(jump[idx[k]] > 0),
                    "rise_end": bool(jump[b] < 0)})
    return sorted(out, key=lambda r: r["start"])


def situation(low_safety: bool, both_sides: bool, goal_in_region: bool, wide: bool) -> str:
    """The situation table (see the module notes).

    Examples
    --------
    >>> situation(True, False, True, True), situation(False, False, False, True)
    ('LS1', 'HSWR')
    """
    if low_safety:
        return "LS2" if both_sides else "LS1"
    if goal_in_region:
        return "HSGR"
    return "HSWR" if wide else "HSNR"


def _in_region(i: int, r: dict[str, Any], n: int) -> bool:
    return (i - r["start"]) % n < r["width"]


def _gap(depth: NDArray[np.float64], edge: int, sigma: int, region: dict[str, Any],
         R: float, d_s: float, far: float) -> tuple[float, float, bool]:
    """The gap at a region's rising ``edge``: width, aim and whether it can be reached.

    The width (m) runs from the obstacle point ``A`` on the gap's near side to the
    nearest point ``B`` of the region or of the far side beyond it (infinite when
    nothing is seen there: ``depth >= far``). The robot aims
    past ``A`` by ``atan((R + d_s) / |A|)`` (at most half-way round to ``B`` when ``B``
    is not more than ``2 R`` deeper than ``A``); the gap
    can be reached when the robot's disc slides that way, past every point of the
    diagram, until it is abreast of ``A``. Returns ``(width, aim, reachable)``.
    """
    n = len(depth)
    step = 2.0 * math.pi / n
    near = (edge - sigma) % n
    other = (region["start"] - 1) % n if sigma < 0 else (region["end"] + 1) % n
    idx = np.array([(region["start"] + k) % n for k in range(region["width"])] + [other])
    ax, ay = depth[near] * math.cos(near * step), depth[near] * math.sin(near * step)
    ra = math.hypot(ax, ay)
    th_a = math.atan2(ay, ax)
    idx = idx[depth[idx] < far]          # the obstacles seen across the gap
    width, half = math.inf, math.pi
    if len(idx):
        qx, qy = depth[idx] * np.cos(idx * step), depth[idx] * np.sin(idx * step)
        dist = np.hypot(qx - ax, qy - ay)
        k = int(np.argmin(dist))
        width = float(dist[k])
        if float(depth[idx[k]]) <= ra + 2.0 * R:    # B about as near as A: stay between
            half = abs(wrap_angle(math.atan2(qy[k], qx[k]) - th_a)) / 2.0
    aim = th_a + sigma * min(math.atan2(R + d_s, ra), half)
    ang = np.arange(n) * step
    px, py = depth * np.cos(ang), depth * np.sin(ang)
    reach = ra
    free = free_distance(np.ascontiguousarray(px), np.ascontiguousarray(py), 0.0, 0.0, aim,
                         R, reach + 0.01)
    return width, aim, free >= reach


def _navigable(depth: NDArray[np.float64], edge: int, sigma: int, region: dict[str, Any],
               R: float, d_s: float, far: float) -> bool:
    width, _, reachable = _gap(depth, edge, sigma, region, R, d_s, far)
    return width > 2.0 * R and reachable


def analyse(d: NDArray[np.float64], robot_radius: float, goal_angle: float,
            goal_reachable: bool, d_s: float, s_max: int, max_range: float) -> dict[str, Any]:
    """Gaps, the selected region, the situation and ``theta_sol`` from a nearness diagram.

    ``d`` per sector (``inf`` where nothing was seen), the goal's direction (world,
    rad), whether the robot can slide straight to it. Returns ``situation`` (or
    ``None``: no region), ``theta`` (rad), ``s_rd``, ``s_od``, ``sigma``,
    ``region``, ``regions``, ``closest`` (sector of the nearest return) and
    ``clearance`` (its distance from the robot's edge), ``low_safety``.
    """
    n = len(d)
    step = 2.0 * math.pi / n
    R = robot_radius
    far = max_range + 4.0 * R
    depth = np.where(np.isfinite(d), d, far)
    regs = regions(depth, R)
    gi = round((goal_angle % (2.0 * math.pi)) / step) % n
    clear = depth - R
    k_obs = int(np.argmin(clear))
    c_obs = float(clear[k_obs])
    low = c_obs < d_s
    out: dict[str, Any] = {"regions": regs, "closest": k_obs, "clearance": c_obs,
                           "low_safety": bool(low), "situation": None, "theta": None,
                           "s_rd": None, "s_od": None, "sigma": 0, "region": None}
    region = None
    if goal_reachable:
        s_rd, sigma = gi, 0
        region = next((r for r in regs if _in_region(gi, r, n)), None)
        theta_rd = goal_angle
    else:
        cands = []
        for r in regs:
            for edge, rises, sg in ((r["start"], r["rise_start"], 1),
                                    (r["end"], r["rise_end"], -1)):
                if rises:
                    cands.append((min((edge - gi) % n, (gi - edge) % n), edge, sg, r))
        best = next((c for c in sorted(cands, key=lambda c: c[0])
                     if _navigable(depth, c[1], c[2], c[3], R, d_s, far)), None)
        if best is None:
            return out
        _, s_rd, sigma, region = best
        theta_rd = s_rd * step
    out.update(s_rd=s_rd, sigma=sigma, region=region)
    if region is not None:
        out["s_od"] = region["end"] if sigma >= 0 else region["start"]
    # which sides of the gap's direction the obstacles in the security zone are on
    sec = np.arange(n) * step
    rel = (sec - theta_rd + math.pi) % (2.0 * math.pi) - math.pi
    inside = clear < d_s
    left = bool(np.any(inside & (rel > 1e-9)))
    right = bool(np.any(inside & (rel < -1e-9)))
    wide = region is not None and region["width"] > s_max
    sit = situation(bool(low), left and right, goal_reachable, wide)
    out["situation"] = sit
    if sit == "HSGR":
        theta = goal_angle
    elif sit == "HSWR":
        theta = theta_rd + sigma * (s_max / 2) * step
    elif sit == "HSNR":
        assert region is not None
        theta = _gap(depth, s_rd, sigma, region, R, d_s, far)[1]
    else:
        if sigma != 0:
            d_rd = float(depth[(s_rd - sigma) % n])   # the gap's near side
            alpha = math.atan2(R + d_s, max(d_rd, 1e-6))
            theta_gap = theta_rd + sigma * alpha
        else:
            theta_gap = goal_angle
        if sit == "LS1":
            phi = wrap_angle(k_obs * step - theta_gap)
            gamma = (math.pi - abs(phi)) * (1.0 - max(c_obs, 0.0) / d_s)
            # away from the obstacle; one nearly straight ahead is passed on the
            # region's side (a tie broken by noise would flip the robot back and forth)
            away = -math.copysign(1.0, phi) if abs(phi) > _AHEAD or sigma == 0 else sigma
            theta = theta_gap + away * gamma
        else:
            rel_g = (sec - theta_gap + math.pi) % (2.0 * math.pi) - math.pi
            lmask = inside & (rel_g > 0)
            rmask = inside & (rel_g < 0)
            if not lmask.any() or not rmask.any():   # both sides of theta_rd, one of theta_gap
                lmask, rmask = inside & (rel > 1e-9), inside & (rel < -1e-9)
            li = np.nonzero(lmask)[0]
            ri = np.nonzero(rmask)[0]
            kl = int(li[np.argmin(clear[li])])
            kr = int(ri[np.argmin(clear[ri])])
            th_l, th_r = kl * step, kr * step
            med = th_r + ((th_l - th_r) % (2.0 * math.pi)) / 2.0
            c = (math.pi / 4) * (float(clear[kl]) - float(clear[kr])) / d_s
            theta = med + max(-math.pi / 4, min(math.pi / 4, c))
    out["theta"] = wrap_angle(theta)
    return out


@register
class NearnessDiagram(Controller):
    """Nearness-Diagram navigation (see the module notes).

    Set in a scenario as ``controller.params``.

    Parameters
    ----------
    sectors : int
        Sectors of the diagram (180: 2 degrees each).
    d_s : float
        Security distance from the robot's edge, m.
    s_max : int
        Sectors of a wide region (45: a quarter turn).
    speed : float
        Top speed, m/s (0: the robot's).
    safety_margin : float
        Metres beyond the radius that the safety guard keeps.
    lookahead : float
        Metres along the global path to the target, when there is one.
    """

    name: ClassVar[str] = "nd"
    summary: ClassVar[str] = ("Nearness-Diagram navigation (Minguez & Montano 2004): gaps, "
                              "regions, five situations")
    defaults: ClassVar[dict[str, Any]] = {
        "sectors": 180,
        "d_s": 0.3,
        "s_max": 45,
        "speed": 0.0,
        "safety_margin": 0.03,
        "lookahead": 1.0,
    }

    def reset(self, goal: tuple[float, float], state: State) -> None:
        """Start a run."""
        super().reset(goal, state)
        self._local = LocalGoal(self.params["lookahead"],
                                self.robot.radius + self.params["safety_margin"])
        self.counts = dict.fromkeys(SITUATIONS, 0)
        self.blocked = 0

    def evaluate(self, obs: Observation) -> dict[str, Any]:
        """The diagram and :func:`analyse`'s answer for this observation."""
        p = self.params
        st = obs.state
        ox, oy = scan_xy(obs)
        d = nearness(ox, oy, st.x, st.y, p["sectors"])
        tgt = self._local.target(obs, self.goal)
        dist = math.hypot(tgt[0] - st.x, tgt[1] - st.y)
        ga = math.atan2(tgt[1] - st.y, tgt[0] - st.x)
        reach = free_distance(ox, oy, st.x, st.y, ga, self.robot.radius, dist + 0.01) >= dist
        out = analyse(d, self.robot.radius, ga, reach, p["d_s"], p["s_max"],
                      obs.scan.max_range)
        out["d"] = d
        out["target"] = tgt
        return out

    def step(self, obs: Observation) -> Command:
        """One control period (see the module notes)."""
        p = self.params
        st = obs.state
        ev = self.evaluate(obs)
        if self.record:
            self.last_debug = {"nd": ev}
        ox, oy = scan_xy(obs)
        clearance = self.robot.radius + p["safety_margin"]
        if ev["situation"] is None:
            self.blocked += 1
            tgt = ev["target"]
            head = math.atan2(tgt[1] - st.y, tgt[0] - st.x)
            cmd = steer(self.robot, st, head, 0.0, obs.dt, ox, oy, clearance)
            return cmd._replace(flag="blocked", note="ND: no region to move to")
        self.counts[ev["situation"]] += 1
        vmax = p["speed"] if p["speed"] > 0 else self.robot.max_speed
        speed = vmax
        if ev["low_safety"]:
            speed = vmax * max(ev["clearance"], 0.0) / p["d_s"]
        dist = math.hypot(self.goal[0] - st.x, self.goal[1] - st.y)
        speed = min(speed, math.sqrt(2.0 * self.robot.max_accel * dist))
        return steer(self.robot, st, ev["theta"], speed, obs.dt, ox, oy, clearance)

    def report(self) -> dict[str, Any]:
        """Control steps spent in each situation, and without a region."""
        return {"situations": dict(self.counts), "steps_without_region": self.blocked}
