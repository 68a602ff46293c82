r"""Optimal reciprocal collision avoidance (``--controller orca``).

ORCA (van den Berg, Guy, Lin and Manocha 2011) turns each neighbour's truncated
velocity obstacle into a half-plane of velocities and takes the velocity nearest the
preferred one in all of them. Each control period (the shared steps in
:mod:`navlab.local.velocity.common`):

1. the preferred velocity ``v_pref`` towards the goal or the global path's
   lookahead point, at the cruise speed;
2. the neighbours: the moving discs of ``Observation.moving`` (horizon
   ``time_horizon``, their radius grown with the time ahead) and the static
   obstacles near the robot as points at rest (horizon ``time_horizon_static``);
3. for each, the ORCA half-plane about the robot's present velocity ``v_now``
   (:func:`navlab.local.velocity.geometry.orca_line`): ``u`` is the smallest change
   of the relative velocity ``v_now - v_j`` that reaches the edge of the velocity
   obstacle, and the half-plane, bounded through ``v_now + share u`` at right angles
   to ``u``, holds the velocities on the far side of that edge. ``share = 1`` (full
   responsibility) against the static points and the moving discs: people and
   other obstacles do not run ORCA. ``reciprocal: true`` takes ``share = 1/2``
   against the moving discs, for robots that all run ORCA and each take half;
4. the new velocity, from the small linear programs of the paper
   (:mod:`navlab.local.velocity.lp`): the nearest ``v_pref`` within the disc of the
   cruise speed and every half-plane; when they have no common point, the velocity
   whose largest penetration into a moving disc's half-plane is least, the static
   points' half-planes kept as hard constraints (they always allow the stop, unless
   the robot is already within the safety margin of a wall: then they are relaxed
   too);
5. the command that follows it within the robot's limits, and the safety guard.

With ``share = 1`` a half-plane is a supporting line of the (convex) velocity
obstacle, so a velocity that meets every half-plane is outside every velocity
obstacle: no contact within the horizons if everything keeps its velocity.

Parameters (``controller.params``), besides the shared ones: ``reciprocal`` (bool).
"""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np

from navlab.local.base import Observation
from navlab.local.registry import register
from navlab.local.velocity.common import COMMON_DEFAULTS, Neighbours, VelocityController
from navlab.local.velocity.geometry import orca_lines
from navlab.local.velocity.lp import solve
from navlab.robot.model import State

__all__ = ["ORCA"]


@register
class ORCA(VelocityController):
    """ORCA (see the module notes for the steps and the parameters)."""

    name: ClassVar[str] = "orca"
    summary: ClassVar[str] = ("ORCA (van den Berg et al. 2011): a half-plane per neighbour, "
                              "the nearest velocity to the preferred one by a 2-D LP")
    defaults: ClassVar[dict[str, Any]] = {**COMMON_DEFAULTS, "reciprocal": False}

    def reset(self, goal: tuple[float, float], state: State) -> None:
        """Start a run."""
        super().reset(goal, state)
        #: periods whose half-planes had no common point (the 3-D program ran), and in
        #: which even the static ones had none
        self.infeasible_lps = 0
        self.static_infeasible = 0

    def lines(self, obs: Observation, nb: Neighbours) -> np.ndarray:
        """The ORCA half-planes, rows ``(point_x, point_y, dir_x, dir_y)``, static first."""
        share = np.ones(len(nb))
        if self.params["reciprocal"]:
            share[nb.n_static:] = 0.5
        st = obs.state
        return orca_lines((st.vx, st.vy), nb.rel, nb.vel, nb.radius, nb.growth, nb.horizon,
                          share, obs.dt)

    def choose(self, obs: Observation, pref: tuple[float, float],
               nb: Neighbours) -> tuple[tuple[float, float], dict[str, Any]]:
        """The solution of the linear program (see the module notes, step 4)."""
        if len(nb) == 0:
            return pref, {"avoiding": False, "feasible": True}
        L = self.lines(obs, nb)
        res = solve(L, self.cruise, pref, nb.n_static)
        if not res.feasible:
            self.infeasible_lps += 1
        if not res.hard_feasible:
            self.static_infeasible += 1
        # v_pref outside a half-plane: the robot had to give way
        side = L[:, 2] * (pref[1] - L[:, 1]) - L[:, 3] * (pref[0] - L[:, 0])
        info = {"avoiding": bool(np.any(side < 0.0)), "feasible": res.feasible,
                "violation": res.violation if np.isfinite(res.violation) else None}
        if self.record:
            info["lines"] = L.tolist()
        return res.v, info

    def report(self) -> dict[str, Any]:
        """The shared counts and the infeasible linear programs."""
        return {**super().report(), "infeasible_lps": self.infeasible_lps,
                "static_infeasible": self.static_infeasible}
