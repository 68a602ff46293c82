r"""VFH+ (Ulrich and Borenstein 1998) as a controller (``--controller vfh``).

The Vector Field Histogram+ reduces the obstacles around the robot to a polar
histogram and steers into its openings. Each control period (names as in the
paper; angles in the world frame, sector ``k`` centred at ``k alpha``):

1. **Active cells**: the scan's returns, binned into the known map's cells, within
   the active window of ``w_s x w_s`` cells centred on the robot (its inscribed
   circle, radius ``(w_s - 1) / 2`` cells, or less near the goal: the cells beyond
   the goal's distance plus ``r_rs`` are not on the way to it). Each cell is one reading: certainty
   ``c_ij = 1`` (the paper accumulates readings in a histogram grid; a 360-beam scan
   sees every cell in its range each period).
2. **Primary polar histogram**: a cell at distance ``d_ij`` and direction ``beta_ij``
   (placed at its nearest return) has magnitude ``m_ij = c_ij^2 (a - b d_ij^2)``,
   with ``a - b d_max^2 = 1`` at the
   window's radius ``d_max``, and is **enlarged** by
   ``gamma_ij = arcsin(r_rs / d_ij)``, ``r_rs = robot radius + d_s``:
   ``H^p_k = sum m_ij`` over the cells with ``k alpha`` in
   ``[beta_ij - gamma_ij, beta_ij + gamma_ij]``.
3. **Binary polar histogram** with hysteresis: ``H^b_k = 1`` above ``tau_high``, ``0``
   below ``tau_low``, and as in the previous period in between.
4. **Masked polar histogram**: a differential drive moving at ``v`` cannot turn
   tighter than ``r = v / max_omega`` to either side. A cell closer than
   ``r + r_rs`` to the right (left) turning circle's centre blocks every direction
   beyond it on that side: ``phi_r`` (``phi_l``) is the direction of the blocking
   cell closest to the heading on the right (left), ``theta + pi`` if none.
   ``H^m_k = 0`` (free) when ``H^b_k = 0`` and ``k alpha`` lies in
   ``[phi_r, theta] ∪ [theta, phi_l]``; else 1. (A holonomic robot masks nothing.)
5. **Valleys** (openings): runs of free sectors, borders ``k_r`` (right) and ``k_l``.
   A valley wider than ``s_max`` sectors gives the candidates ``k_r + s_max / 2``,
   ``k_l - s_max / 2`` and the target sector ``k_t`` if it lies between them; a
   narrow one its middle ``(k_r + k_l) / 2``.
6. **Cost**: ``g(c) = mu1 Delta(c, k_t) + mu2 Delta(c, theta / alpha)
   + mu3 Delta(c, k_{n,i-1})`` (``Delta``: the angular distance in sectors; the
   paper asks ``mu1 > mu2 + mu3`` for a goal-oriented robot); the candidate of least
   cost is the new direction ``k_n``.

Speed as in the VFH papers: ``V = V_max (1 - min(H^p_c, h_m) / h_m)`` with ``H^p_c``
the primary density in the chosen direction, then the shared safety guard
(:func:`navlab.local.reactive.guard`: the robot can always stop before what its scan
shows). With no valley the robot brakes and turns towards the target, flagging
``blocked``.

The target sector ``k_t`` points at the goal, or as the navigator's local layer at
the visible point of the global path ``lookahead`` metres ahead.
"""

from __future__ import annotations

import math
from typing import Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from navlab.local.base import Controller, Observation
from navlab.local.reactive import LocalGoal, scan_xy, steer
from navlab.local.registry import register
from navlab.robot.model import Command, State

__all__ = ["VFHPlus", "angular_distance", "valleys"]


def angular_distance(c1: float | NDArray[np.float64], c2: float, n: int) -> Any:
    """``Delta(c1, c2) = min(|c1 - c2|, |c1 - c2 - n|, |c1 - c2 + n|)`` in sectors.

    Examples
    --------
    >>> angular_distance(1, 70, 72), angular_distance(10, 20, 72)
    (3, 10)
    """
    d = np.abs(np.asarray(c1) - c2) % n
    out = np.minimum(d, n - d)
    return out.item() if np.ndim(out) == 0 else out


def valleys(masked: NDArray[np.bool_]) -> list[tuple[int, int]]:
    """The runs of free sectors (``masked == False``) as ``(k_r, k_l)``, circularly.

    ``k_r`` is the first free sector counter-clockwise, ``k_l`` the last; a run that
    wraps round has ``k_l < k_r``. All free: ``[(0, n - 1)]``.

    Examples
    --------
    >>> valleys(np.array([1, 0, 0, 1, 1, 0, 0, 0], bool))
    [(1, 2), (5, 7)]
    >>> valleys(np.array([0, 1, 1, 0, 0], bool))
    [(3, 0)]
    """
    n = len(masked)
    free = ~np.asarray(masked, dtype=bool)
    if free.all():
        return [(0, n - 1)]
    if not free.any():
        return []
    start = int(np.argmax(~free))   # a blocked sector: runs start after it
    out: list[tuple[int, int]] = []
    k = 0
    while k < n:
        i = (start + k) % n
        if free[i]:
            j = k
            while j + 1 < n and free[(start + j + 1) % n]:
                j += 1
            out.append((i, (start + j) % n))
            k = j + 1
        else:
            k += 1
    return sorted(out)


@register
class VFHPlus(Controller):
    """VFH+ (see the module notes for the steps and the parameters' meaning).

    Set in a scenario as ``controller.params``.

    Parameters
    ----------
    alpha : float
        Sector width, degrees (5: 72 sectors).
    w_s : int
        Active window, cells a side (33).
    d_s : float
        Safety distance added to the robot's radius for the enlargement, m.
    a : float
        ``m_ij = a - b d^2`` at ``d = 0`` (``b`` follows from ``a - b d_max^2 = 1``).
    tau_low, tau_high : float
        Hysteresis thresholds of the binary histogram.
    s_max : int
        Sectors of a wide valley.
    mu1, mu2, mu3 : float
        Cost weights: target, current heading, previous direction.
    h_m : float
        Density at which the speed falls to zero.
    speed : float
        ``V_max``, m/s (0: the robot's).
    safety_margin : float
        Metres beyond the robot's radius that the safety guard keeps.
    lookahead : float
        Metres along the global path to the target, when there is one.
    """

    name: ClassVar[str] = "vfh"
    summary: ClassVar[str] = ("VFH+ (Ulrich & Borenstein 1998): masked polar histogram, "
                              "valleys, cost")
    defaults: ClassVar[dict[str, Any]] = {
        "alpha": 5.0,
        "w_s": 33,
        "d_s": 0.05,
        "a": 5.0,
        "tau_low": 2.0,
        "tau_high": 3.0,
        "s_max": 16,
        "mu1": 5.0,
        "mu2": 2.0,
        "mu3": 2.0,
        "h_m": 20.0,
        "speed": 0.0,
        "safety_margin": 0.03,
        "lookahead": 1.0,
    }

    def reset(self, goal: tuple[float, float], state: State) -> None:
        """Start a run."""
        super().reset(goal, state)
        p = self.params
        self.n = max(round(360.0 / p["alpha"]), 4)
        self.binary = np.zeros(self.n, dtype=bool)
        self.k_prev = self.sector_of(state.theta)
        self._local = LocalGoal(p["lookahead"], self.robot.radius + p["safety_margin"])
        self.no_valley = 0

    def sector_of(self, angle: float) -> float:
        """A world direction (rad) in sectors (fractional, in ``[0, n)``)."""
        return (angle % (2.0 * math.pi)) / (2.0 * math.pi) * self.n

    def angle_of(self, k: float) -> float:
        """A sector (possibly fractional) as a world direction (rad)."""
        return (k % self.n) * 2.0 * math.pi / self.n

    # -------------------------------------------------------------- the steps
    def active_cells(self, obs: Observation) -> tuple[NDArray[np.float64], float]:
        """The cells with a return in the active window, and ``d_max`` (m).

        A cell stands at its nearest return (a point of the obstacle's surface,
        ``(k, 2)``, metres), not at its centre half a cell deeper, so that the
        enlargement keeps ``d_s`` from the surface itself.
        """
        f = obs.known.frame
        d_max = (self.params["w_s"] - 1) / 2 * f.res
        pts = obs.scan.points()
        st = obs.state
        if len(pts) == 0:
            return np.zeros((0, 2)), d_max
        d = np.hypot(pts[:, 0] - st.x, pts[:, 1] - st.y)
        keep = d <= d_max
        pts, d = pts[keep], d[keep]
        ij = np.floor((pts - (f.ox, f.oy)) / f.res).astype(np.int64)
        # one point per cell: its nearest return (on the obstacle's surface)
        order = np.lexsort((d, ij[:, 1], ij[:, 0]))
        ij, pts = ij[order], pts[order]
        first = np.ones(len(ij), dtype=bool)
        first[1:] = np.any(ij[1:] != ij[:-1], axis=1)
        return pts[first], d_max

    def evaluate(self, obs: Observation, *, update: bool = True) -> dict[str, Any]:
        """Every step's arrays (for tests and pictures); ``update`` keeps the hysteresis.

        Returns ``primary``, ``binary``, ``masked`` (bool, True = blocked),
        ``phi_r``, ``phi_l`` (rad, world), ``valleys`` [(k_r, k_l)], ``candidates``,
        ``costs``, ``chosen`` (a sector or None) and ``k_t``.
        """
        p = self.params
        st = obs.state
        n = self.n
        cells, d_max = self.active_cells(obs)
        r_rs = self.robot.radius + p["d_s"]
        # nothing beyond the goal is in the way to it: the window ends there
        gd = math.hypot(self.goal[0] - st.x, self.goal[1] - st.y)
        if gd + r_rs < d_max:
            cd = np.hypot(cells[:, 0] - st.x, cells[:, 1] - st.y)
            cells = cells[cd <= gd + r_rs]
        a = p["a"]
        b = (a - 1.0) / (d_max * d_max) if d_max > 0 else 0.0
        dx = cells[:, 0] - st.x
        dy = cells[:, 1] - st.y
        d = np.hypot(dx, dy)
        beta = np.arctan2(dy, dx)
        m = np.maximum(a - b * d * d, 0.0)                    # c_ij = 1
        gamma = np.arcsin(np.minimum(1.0, r_rs / np.maximum(d, 1e-9)))
        sec = np.arange(n) * 2.0 * math.pi / n
        diff = np.abs((sec[None, :] - beta[:, None] + math.pi) % (2.0 * math.pi) - math.pi)
        covers = diff <= gamma[:, None]
        primary = (m[:, None] * covers).sum(axis=0) if len(cells) else np.zeros(n)
        binary = np.where(primary > p["tau_high"], True,
                          np.where(primary < p["tau_low"], False, self.binary))
        if update:
            self.binary = binary
        # masking by the turning circles
        th = st.theta
        phi_r, phi_l = -math.pi, math.pi   # relative to the heading
        if not self.robot.holonomic and st.v > 1e-9 and len(cells):
            r = st.v / self.robot.max_omega
            cr = (st.x + r * math.sin(th), st.y - r * math.cos(th))
            cl = (st.x - r * math.sin(th), st.y + r * math.cos(th))
            rel = (beta - th + math.pi) % (2.0 * math.pi) - math.pi
            lim2 = (r + r_rs) ** 2
            block_r = ((cells[:, 0] - cr[0]) ** 2 + (cells[:, 1] - cr[1]) ** 2) < lim2
            block_l = ((cells[:, 0] - cl[0]) ** 2 + (cells[:, 1] - cl[1]) ** 2) < lim2
            right = block_r & (rel < 0)
            left = block_l & (rel > 0)
            if right.any():
                phi_r = float(rel[right].max())
            if left.any():
                phi_l = float(rel[left].min())
        rel_sec = (sec - th + math.pi) % (2.0 * math.pi) - math.pi
        allowed = (rel_sec >= phi_r) & (rel_sec <= phi_l)
        masked = binary | ~allowed
        tgt = self._local.target(obs, self.goal) if update else self._target_peek(obs)
        k_t = self.sector_of(math.atan2(tgt[1] - st.y, tgt[0] - st.x))
        vs = valleys(masked)
        s_max = p["s_max"]
        cands: list[float] = []
        for kr, kl in vs:
            width = (kl - kr) % n + 1
            if width >= n:               # no obstacle at all: straight at the target
                cands.append(k_t)
                continue
            if width > s_max:
                cr_ = kr + s_max / 2
                cl_ = kl - s_max / 2 if kl >= kr else kl + n - s_max / 2
                cands += [cr_ % n, cl_ % n]
                kt = k_t if k_t >= kr else k_t + n
                if cr_ <= kt <= cl_:
                    cands.append(k_t)
            else:
                mid = kr + ((kl - kr) % n) / 2
                cands.append(mid % n)
        costs = [p["mu1"] * angular_distance(c, k_t, n)
                 + p["mu2"] * angular_distance(c, self.sector_of(th), n)
                 + p["mu3"] * angular_distance(c, self.k_prev, n) for c in cands]
        chosen = cands[int(np.argmin(costs))] if cands else None
        return {"primary": primary, "binary": binary, "masked": masked,
                "phi_r": th + phi_r, "phi_l": th + phi_l, "valleys": vs,
                "candidates": cands, "costs": costs, "chosen": chosen, "k_t": k_t,
                "target": tgt, "cells": cells}

    def _target_peek(self, obs: Observation) -> tuple[float, float]:
        if obs.path is None or self._local.cursor is None:
            return self.goal
        t = self._local.cursor.lookahead(self._local.lookahead)
        return float(t[0]), float(t[1])

    # -------------------------------------------------------------------- step
    def step(self, obs: Observation) -> Command:
        """One control period (see the module notes)."""
        p = self.params
        st = obs.state
        ev = self.evaluate(obs)
        ox, oy = scan_xy(obs)
        clearance = self.robot.radius + p["safety_margin"]
        if self.record:
            self.last_debug = {"vfh": ev}
        k = ev["chosen"]
        if k is None:
            self.no_valley += 1
            tgt = ev["target"]
            head = math.atan2(tgt[1] - st.y, tgt[0] - st.x)
            cmd = steer(self.robot, st, head, 0.0, obs.dt, ox, oy, clearance)
            return cmd._replace(flag="blocked", note="VFH+: no opening in the masked histogram")
        self.k_prev = k
        vmax = p["speed"] if p["speed"] > 0 else self.robot.max_speed
        kk = round(k) % self.n
        h_c = min(float(ev["primary"][kk]), p["h_m"])
        speed = vmax * (1.0 - h_c / p["h_m"])
        dist = math.hypot(self.goal[0] - st.x, self.goal[1] - st.y)
        speed = min(speed, math.sqrt(2.0 * self.robot.max_accel * dist))
        head = self.angle_of(k)
        return steer(self.robot, st, head, speed, obs.dt, ox, oy, clearance)

    def report(self) -> dict[str, Any]:
        """Steps with no opening in the masked histogram."""
        return {"steps_without_valley": self.no_valley, "sectors": self.n}
