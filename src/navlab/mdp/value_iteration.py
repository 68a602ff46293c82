"""Value iteration on a :class:`~navlab.mdp.model.GridMDP` (compiled Gauss-Seidel sweeps).

Each sweep visits the cells nearest the goal first (by the deterministic distance),
each cell updated in place from its neighbours' newest values, with the bump
self-loop solved exactly (see :mod:`navlab.mdp._kernels`). Iteration stops when a
sweep changes no value by more than ``tolerance`` *and* the Bellman residual
``max_s |min_a Q_a(s) - V(s)|`` of the values, computed separately with the plain
Bellman operator, is at most ``tolerance``. Only cells from which the goal can be
reached are swept (the others stay inf: a slip never leaves a cell's connected
region, since every move is reversible).

Sweeps needed grow with the distance to the goal times the slip: a slip couples a
cell to neighbours about as far from the goal, which the sweep may reach after it
(81 sweeps on a 1024x1024 random map at slip 0.2, ``benchmarks/bench_replan.py``).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from navlab.core.errors import InvalidOption
from navlab.mdp import _kernels as K
from navlab.mdp.model import GridMDP
from navlab.planners.graph.best_first import distance_field
from navlab.planners.timing import Stopwatch, ensure

__all__ = ["ValueIterationResult", "value_iteration"]


@dataclass(frozen=True, eq=False)
class ValueIterationResult:
    """Expected cost-to-go of every cell and the greedy policy.

    Attributes
    ----------
    mdp : GridMDP
    values : ndarray of float64, shape (H, W)
        ``[y, x]``: the expected cost to the goal under the optimal policy; 0 at the
        goal, inf where the goal cannot be reached, nan on obstacles.
    policy : ndarray of int8, shape (H, W)
        ``[y, x]``: the direction code (:data:`navlab.mdp.model.DIRECTIONS`) of the
        greedy action, -1 at the goal, on obstacles and where the goal is unreachable.
    iterations : int
        Sweeps run.
    residual : float
        Bellman residual of ``values`` at the end.
    converged : bool
        Whether ``residual <= tolerance`` (else ``max_iterations`` or the time limit
        stopped it).
    tolerance : float
    time_ms : float
        Wall time of the sweeps and the residual checks (one-time work left out).
    setup_ms : float
        Wall time of the one-time work this call paid for: the kernels compiled or
        loaded (a warm-up on a tiny map, the first call of a process).
    compiled : bool
        Whether this call compiled numba kernels or loaded them from the disk cache.
    """

    mdp: GridMDP
    values: NDArray[np.float64]
    policy: NDArray[np.int8]
    iterations: int
    residual: float
    converged: bool
    tolerance: float
    time_ms: float
    setup_ms: float = 0.0
    compiled: bool = False

    def expected_cost(self, cell: tuple[int, int]) -> float:
        """The value of ``cell``: the expected cost from there to the goal."""
        return float(self.values[cell[1], cell[0]])

    def to_dict(self) -> dict[str, Any]:
        """The summary fields of ``navlab policy --json``."""
        m = self.mdp
        return {
            "goal": list(m.goal), "slip": m.slip, "collision_cost": m.collision_cost,
            "iterations": self.iterations,
            "residual": self.residual if math.isfinite(self.residual) else None,
            "tolerance": self.tolerance, "converged": self.converged,
            "time_ms": self.time_ms, "setup_ms": self.setup_ms, "compiled": self.compiled,
            "reachable_cells": int(np.isfinite(self.values).sum()),
        }


def value_iteration(mdp: GridMDP, *, tolerance: float = 1e-6, max_iterations: int = 100_000,
                    init: str = "distance", time_limit: float | None = None,
                    ) -> ValueIterationResult:
    """Solve the MDP's Bellman equation to a residual of ``tolerance``.

    Parameters
    ----------
    mdp : GridMDP
    tolerance : float
        Bound on the Bellman residual (>= 0; 0 iterates to an exact fixed point,
        which with ``slip = 0`` a finite number of sweeps reaches).
    max_iterations : int
        Bound on the sweeps.
    init : {"distance", "inf"}
        Start from the deterministic cost-to-go (Dijkstra from the goal) or from
        inf everywhere but the goal.
    time_limit : float, optional
        Seconds; stop (not converged) past it.

    Examples
    --------
    >>> import numpy as np
    >>> from navlab import GridMap
    >>> from navlab.mdp import GridMDP
    >>> grid = GridMap.from_occupancy(np.zeros((1, 4), bool))
    >>> vi = value_iteration(GridMDP(grid, (3, 0), slip=0.0), tolerance=0)
    >>> vi.values.tolist(), vi.policy.tolist()             # east, east, east, goal
    ([[3.0, 2.0, 1.0, 0.0]], [[0, 0, 0, -1]])
    >>> from navlab import MoveModel                        # half the moves slip into a wall:
    >>> vi = value_iteration(GridMDP(grid, (3, 0), slip=0.5, moves=MoveModel(connectivity=4)))
    >>> vi.values.round(9).tolist(), vi.converged            # two tries per step
    ([[6.0, 4.0, 2.0, 0.0]], True)
    """
    if isinstance(tolerance, bool) or not (isinstance(tolerance, int | float)
                                           and math.isfinite(tolerance) and tolerance >= 0):
        raise InvalidOption(f"tolerance must be a finite number >= 0, got {tolerance!r}")
    if init not in ("distance", "inf"):
        raise InvalidOption(f"init must be 'distance' or 'inf', got {init!r}")
    watch = Stopwatch()
    ensure("mdp", _warm)  # the kernels, once per process (one-time work: setup_ms)
    t0 = time.perf_counter()  # (the time limit is wall time)
    a = mdp._arrays
    m = mdp.moves
    dist = distance_field(mdp.grid, mdp.goal, connectivity=m.connectivity,
                          diagonal_cost=m.diagonal_cost, corner_cutting=m.corner_cutting)
    V = np.full(a["hp"] * a["wp"], np.inf)
    reach = np.zeros_like(V, dtype=bool)
    mdp.unpad(reach)[...] = np.isfinite(dist)
    cells = a["cells"][reach[a["cells"]]]
    # nearest the goal first (by the deterministic distance): every cell's aimed
    # neighbour on a shortest path is updated earlier in the same sweep, so values
    # travel outwards along the shortest paths as Dijkstra settles them; the slips'
    # coupling to cells of about the same distance is what takes further sweeps
    d_pad = np.full(V.shape[0], np.inf)
    mdp.unpad(d_pad)[...] = dist
    cells = cells[np.argsort(d_pad[cells], kind="stable")]
    if init == "distance":
        mdp.unpad(V)[...] = dist
    V[a["goal"]] = 0.0
    args = mdp.kernel_args()
    tol = float(tolerance)
    it = 0
    residual = math.inf
    converged = False
    while it < max_iterations:
        change = K.sweep(cells, True, *args, V)
        it += 1
        if change <= tol:
            residual = float(K.bellman_residual(cells, *args, V))
            if residual <= tol:
                converged = True
                break
        if time_limit is not None and time.perf_counter() - t0 > time_limit:
            break
    if not converged:
        residual = float(K.bellman_residual(cells, *args, V))
        converged = residual <= tol
    pol = np.full(V.shape[0], -1, dtype=np.int8)
    K.greedy_policy(cells, *args, V, pol)
    values = mdp.unpad(V).copy()
    values[mdp.grid.occupancy] = np.nan
    policy = mdp.unpad(pol).copy()
    return ValueIterationResult(
        mdp=mdp, values=values, policy=policy, iterations=it, residual=residual,
        converged=converged, tolerance=tol, **watch.fields())


def _warm() -> None:
    """Value iteration on a tiny map, with slip (every kernel of the sweeps)."""
    from navlab.core.grid import GridMap

    grid = GridMap.from_occupancy(np.zeros((2, 3), dtype=bool))
    value_iteration(GridMDP(grid, (2, 1), slip=0.2, collision_cost=1.0))
