"""Monte Carlo execution in the slipping world: a plan followed blindly vs a policy.

Three ways to drive the same robot through the same stochastic world (seeded, with
common random numbers: episode ``i`` of each strategy draws the same uniforms):

``astar-open-loop``
    A*'s shortest path, its moves replayed in order whatever happens (open loop): a
    slip puts the robot off the path and the rest of the moves go on from there.
``astar-closed-loop``
    The deterministic shortest-path policy (value iteration with slip 0, i.e. A*
    re-planned from wherever the robot is, every step).
``mdp-policy``
    The optimal policy of the slipping MDP: it accounts for the slips, so it keeps
    away from walls where a slip would bump (or cut a corner).

Each reports the success rate (reached the goal within the step limit), the mean
cost (moves plus collision penalties, over all episodes), the mean cost of the
successful ones, bumps and steps.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from navlab.core.grid import GridMap
from navlab.core.problem import MoveModel
from navlab.core.result import PlanResult
from navlab.mdp import _kernels as K
from navlab.mdp.model import DIRECTIONS, GridMDP
from navlab.mdp.value_iteration import ValueIterationResult, value_iteration
from navlab.planners.api import plan

__all__ = ["ExecutionComparison", "ExecutionStats", "compare_execution", "execute_open_loop",
           "execute_policy", "warm_up"]


@dataclass(frozen=True)
class ExecutionStats:
    """What ``episodes`` runs of one strategy did.

    ``traces`` holds the cells ``(x, y)`` of the first few episodes, for pictures.
    """

    name: str
    episodes: int
    success_rate: float
    mean_cost: float
    mean_cost_success: float
    mean_bumps: float
    mean_steps: float
    traces: list[NDArray[np.int64]] = field(default_factory=list, repr=False)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready fields (``None`` for an undefined mean)."""
        def num(v: float) -> float | None:
            return float(v) if math.isfinite(v) else None

        return {"name": self.name, "episodes": self.episodes,
                "success_rate": self.success_rate, "mean_cost": num(self.mean_cost),
                "mean_cost_success": num(self.mean_cost_success),
                "mean_bumps": self.mean_bumps, "mean_steps": self.mean_steps}


def _run(mdp: GridMDP, name: str, start: tuple[int, int], policy: NDArray[np.int8] | None,
         actions: NDArray[np.int64] | None, episodes: int, max_steps: int, seed: int,
         keep: int) -> ExecutionStats:
    a = mdp._arrays
    pol = np.full(a["hp"] * a["wp"], -1, dtype=np.int8)
    if policy is not None:
        mdp.unpad(pol)[...] = policy
    acts = np.zeros(0, dtype=np.int64) if actions is None else np.asarray(actions, np.int64)
    keep = min(keep, episodes)
    trace = np.full((max(keep, 1), max_steps + 1), -1, dtype=np.int64)
    rng = np.random.default_rng(seed)
    cost, steps, bumps, reached = K.simulate(
        *mdp.kernel_args(), mdp.index(start), a["goal"], pol, acts, actions is not None,
        episodes, max_steps, rng, keep, trace)
    traces = []
    for e in range(keep):
        row = trace[e][trace[e] >= 0]
        r, c = np.divmod(row, a["wp"])
        traces.append(np.stack([c - 1, r - 1], axis=1))
    ok = reached.astype(bool)
    return ExecutionStats(
        name=name, episodes=int(episodes), success_rate=float(ok.mean()) if episodes else 0.0,
        mean_cost=float(cost.mean()) if episodes else math.nan,
        mean_cost_success=float(cost[ok].mean()) if ok.any() else math.nan,
        mean_bumps=float(bumps.mean()) if episodes else math.nan,
        mean_steps=float(steps.mean()) if episodes else math.nan, traces=traces)


def execute_policy(mdp: GridMDP, policy: NDArray[np.int8], start: tuple[int, int], *,
                   episodes: int = 1000, max_steps: int = 10_000, seed: int = 0, keep: int = 0,
                   name: str = "policy") -> ExecutionStats:
    """Run a policy (``[y, x]`` direction codes, -1 none) closed loop from ``start``."""
    return _run(mdp, name, start, policy, None, episodes, max_steps, seed, keep)


def execute_open_loop(mdp: GridMDP, path: NDArray[np.int64], *, episodes: int = 1000,
                      seed: int = 0, keep: int = 0, name: str = "open-loop") -> ExecutionStats:
    """Replay a path's moves (cells ``(x, y)``, start first) blindly in the slipping world."""
    p = np.asarray(path, dtype=np.int64).reshape(-1, 2)
    code = {d: k for k, d in enumerate(DIRECTIONS)}
    acts = np.array([code[(int(dx), int(dy))] for dx, dy in np.diff(p, axis=0)], dtype=np.int64)
    start = (int(p[0, 0]), int(p[0, 1]))
    return _run(mdp, name, start, None, acts, episodes, max(len(acts), 1), seed, keep)


@dataclass(frozen=True, eq=False)
class ExecutionComparison:
    """The three strategies on one query (see the module docstring)."""

    mdp: GridMDP
    start: tuple[int, int]
    astar: PlanResult
    shortest: ValueIterationResult
    optimal: ValueIterationResult
    stats: list[ExecutionStats]

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready: the query, A*'s cost, the policy's expected cost, each strategy."""
        return {"start": list(self.start), "goal": list(self.mdp.goal),
                "slip": self.mdp.slip, "collision_cost": self.mdp.collision_cost,
                "astar_cost": self.astar.cost if self.astar.found else None,
                "expected_cost": self.optimal.expected_cost(self.start),
                "shortest_policy_expected_cost": _policy_value(self),
                "strategies": [s.to_dict() for s in self.stats]}


def _policy_value(cmp: ExecutionComparison) -> float | None:
    from navlab.mdp.policy import evaluate_policy

    try:
        v = evaluate_policy(cmp.mdp, cmp.shortest.policy)
    except Exception:  # an improper shortest-path policy in the slipping world
        return None
    x = float(v[cmp.start[1], cmp.start[0]])
    return x if math.isfinite(x) else None


def compare_execution(grid: GridMap, start: tuple[int, int], goal: tuple[int, int], *,
                      slip: float = 0.2, collision_cost: float = 0.0,
                      moves: MoveModel = MoveModel(), episodes: int = 1000, seed: int = 0,
                      tolerance: float = 1e-6, keep: int = 20,
                      optimal: ValueIterationResult | None = None) -> ExecutionComparison:
    """A*'s path open loop, the shortest-path policy and the MDP policy, same world and seed.

    Examples
    --------
    >>> import numpy as np
    >>> from navlab import GridMap
    >>> occ = np.zeros((7, 12), bool); occ[3, 2:10] = True    # a wall to pass
    >>> cmp = compare_execution(GridMap.from_occupancy(occ), (0, 0), (11, 6), slip=0.2,
    ...                         collision_cost=5.0, episodes=500)
    >>> [s.name for s in cmp.stats]
    ['astar-open-loop', 'astar-closed-loop', 'mdp-policy']
    >>> [s.success_rate for s in cmp.stats][1:]      # the policies always arrive
    [1.0, 1.0]
    >>> cmp.stats[2].mean_cost <= cmp.stats[1].mean_cost
    True
    """
    mdp = GridMDP(grid, goal, slip=slip, collision_cost=collision_cost, moves=moves)
    a = plan(grid, start, goal, "astar", connectivity=moves.connectivity,
             diagonal_cost=moves.diagonal_cost, corner_cutting=moves.corner_cutting)
    opt = optimal if optimal is not None else value_iteration(mdp, tolerance=tolerance)
    shortest = value_iteration(GridMDP(grid, goal, slip=0.0, moves=moves), tolerance=0.0)
    steps = max(a.steps, 1)
    limit = 50 * steps + 200
    stats = []
    if a.found:
        stats.append(execute_open_loop(mdp, a.path, episodes=episodes, seed=seed, keep=keep,
                                       name="astar-open-loop"))
    stats.append(execute_policy(mdp, shortest.policy, start, episodes=episodes,
                                max_steps=limit, seed=seed, keep=keep,
                                name="astar-closed-loop"))
    stats.append(execute_policy(mdp, opt.policy, start, episodes=episodes, max_steps=limit,
                                seed=seed, keep=keep, name="mdp-policy"))
    return ExecutionComparison(mdp=mdp, start=(int(start[0]), int(start[1])), astar=a,
                               shortest=shortest, optimal=opt, stats=stats)


def warm_up() -> float:
    """Load (or compile) the MDP's kernels once per process, as one-time work.

    :func:`compare_execution` on a tiny map (value iteration, the seeded Monte Carlo,
    the policy's exact values): what ``navlab policy`` runs. Returns the seconds taken
    (0.0 when warm).
    """
    from navlab.planners.timing import ensure

    def warm() -> None:
        grid = GridMap.from_occupancy(np.zeros((2, 3), dtype=bool))
        compare_execution(grid, (0, 0), (2, 1), slip=0.2, collision_cost=1.0, episodes=4,
                          keep=1)

    return ensure("mdp-execute", warm)
