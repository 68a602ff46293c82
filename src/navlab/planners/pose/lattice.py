r"""A state-lattice planner (Pivtoraiko and Kelly 2005): A* over precomputed motion primitives.

**States** are lattice states: a cell (integer ``x``, ``y``) and one of 16 heading
bins of 22.5 degrees. **Primitives** are motions of the kinematics from a lattice
state that end *exactly* on another one (an integer offset and a heading bin), so the
search never rounds a pose: a path is the primitives' curves joined end to end.

The control set (:func:`control_set`: built once per kinematics and turning radius and
kept in a module-level cache, like JPS+'s jump table; its time is one-time set-up):

* ``car-forward`` and ``car``, forward: for each start bin and each heading change of
  ``c`` bins, the shortest curves at the least turning radius ``R`` (the Reeds-Shepp
  curve when it drives forward only, which is then the Dubins curve too; for
  ``car-forward`` the Dubins curve otherwise) to integer offsets ahead within
  ``ceil(3 max(R, 2))`` cells that are *simple*: at most 1.5 times the straight
  distance; for ``c != 0`` every arc turning the way of ``c`` (a turn, perhaps with a
  straight piece, no counter-steer; so no arc turns more than 90 degrees); for
  ``c = 0`` a line or an S-curve whose arcs turn at most one bin each. Kept:
  ``c = 0``: the 2 shortest that are not multiples of a shorter one (on the bins of the
  axes and diagonals: the line and one lane change to each side); ``c = +-1``: the 2
  shortest each way; ``c = +-2`` and ``c = +-4`` (a quarter turn: U-turns and corners
  at the radius itself when it is a whole number of cells): the shortest each way.
  For ``car``, a curve that reversing would shorten is not kept, so every primitive is
  the kinematics' shortest curve between its ends, and none turns tighter than ``R``.
* ``car``, reverse: the forward primitives driven backwards (from the end state back
  to the start: the same curve, every piece negated, in reverse order). Each primitive
  drives one way: cusps happen only between primitives.
* ``diff``: a line to the lattice neighbour nearest each bin's heading -- ``(1, 0)``,
  ``(2, 1)``, ``(1, 1)``, ``(1, 2)`` and their rotations, forward and in reverse, turned
  on the spot onto the line and back (4.1 degrees on the odd bins) -- and turns on the
  spot by one bin. The radius is not used (a differential drive may turn on the spot).

The curves are computed for bins 0, 1 and 2 (the axis and diagonal bins completed by
their own mirror image), bin 3 is bin 1 mirrored about the diagonal, and the other
twelve bins are rotations by 90 degrees, exact on integer offsets: the set has the
lattice's eight symmetries. Sizes: ``car-forward`` 168 primitives (10 or 11 a bin),
``car`` 336, ``diff`` 64, for every radius. Each primitive keeps its motions
``(curvature or nan, signed length)``, its offset and end bin; the set keeps, per check
step and footprint radius, every primitive's collision samples relative to its start
(:func:`~navlab.planners.pose._common.motion_poses`), which the search only translates.

**Search**: A* with Hybrid A*'s costs (lengths, ``reverse_penalty`` and
``steering_penalty`` multipliers, ``direction_change_penalty`` per cusp,
``rotation_penalty`` per radian on the spot: ``hybrid_astar._cost``; a primitive's cost
is computed once per query) and Hybrid A*'s heuristic: the larger of the curve's length
without obstacles (Reeds-Shepp, Dubins, or the straight line for ``diff``) and the 2D
Dijkstra distance over the cells where the footprint's inscribed disc fits; a closed
set over (x, y, bin). A child enters the open list with the 2D part of its heuristic
alone (a lower bound of the whole), and its curve length is computed when it is first
taken out (it goes back when that raises its ``f``): most children are never taken
out. The children of an expansion have their samples tested together, with the same
exact test as :meth:`~navlab.planners.pose._common.PoseQuery.samples_free`, except where
the start cell's clearance exceeds the primitive's reach plus the footprint's radius
and the half-step pad (no sample can touch an obstacle there: a proof, not counted in
``collision_checks``).

**Off-lattice ends.** A start pose off the lattice (fractional position, a heading
between bins) is joined by the kinematics' shortest curve (collision-checked) to the
lattice states its nearest bin's primitives reach from its nearest cell, and to that
cell's own state. The goal is reached either as a lattice state (when it is one; with
no goal heading, any bin at the goal cell) or by **analytic expansion**: the curve from
an expanded state to the goal pose (Reeds-Shepp, Dubins or turn-drive-turn), tried at
every expansion whose heuristic is within ``4 max(R, 2)`` cells and otherwise every
``h / L`` expansions (``L`` the mean primitive length); with no goal heading, to the
three nearest of the 16 bin headings. The cheapest path found so far is returned as
soon as it costs at most 10% more than the least ``f`` in the open list (with an
admissible heuristic: at most 10% more than the best path of the lattice ending in one
of those curves). When the budget runs out with a path in hand, that path is returned
(with a note). So the path starts exactly at the start pose and ends exactly at the
goal pose (at one of the bin headings when none was given).

Complete only to the resolution of its lattice, and resolution-optimal only within
those 10%: ``NO_PATH`` means the reachable lattice was exhausted (or that the goal is
out of reach even without the kinematics, a proof). The heuristic is Hybrid A*'s, whose
2D part (an 8-connected distance) may exceed the true distance by up to 8%, so even the
10% is not a proof.

``stats``: those of Hybrid A* (``kinematics``, ``footprint``, ``min_turn_radius``,
``arc_length``, ``collision_checks``, ``analytic_expansions`` (tried),
``primitive_length`` (their mean)) and ``primitives`` (the control set's size, all
16 bins).
"""

from __future__ import annotations

import heapq
import math
import threading
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from navlab.core.budget import Budget
from navlab.core.errors import InvalidOption
from navlab.core.problem import Problem
from navlab.core.result import PlanResult, PlanStatus, Roadmap
from navlab.planners._continuous import (
    check_int,
    check_number,
    moves_note,
    warm_on_tiny,
    waypoint_result,
)
from navlab.planners.pose._common import PoseQuery, motion_poses, pose_stats, wrap
from navlab.planners.pose.hybrid_astar import _cost, _curve_motions, _lower_bounds
from navlab.planners.registry import PlannerSpec, register
from navlab.planners.timing import Stopwatch, one_time

__all__ = ["ControlSet", "Primitive", "control_set", "lattice"]

Motion = tuple[float, float]     # (curvature or nan for a turn on the spot, signed length)
#: a search node: (x, y_up, theta, g, parent, segment, last direction, key); the segment
#: is a primitive's index, or the motions of a curve (from an off-lattice start)
Node = tuple[float, float, float, float, int, Any, float, int]

HEADINGS = 16
_D = 2.0 * math.pi / HEADINGS
_TAU = 2.0 * math.pi
#: per |heading change| (bins): how many curves to keep (each way, or each side)
_KEEP = {0: 2, 1: 2, 2: 1, 4: 1}
#: a finished path is returned once it costs at most this much more than the least
#: lower bound (g + h) of the open states
_SLACK = 1.10


@dataclass(frozen=True)
class Primitive:
    """One motion from a lattice state to another.

    Attributes
    ----------
    start_bin, end_bin : int
        Heading bins (``bin * 22.5`` degrees, counter-clockwise).
    offset : (int, int)
        The end cell minus the start cell in the motions' Y-up frame (``dY = -dy``).
    motions : tuple of (float, float)
        ``(curvature, signed length)`` pieces (curvature ``nan``: a turn on the spot
        by the signed angle).
    direction : int
        1 forward, -1 in reverse, 0 on the spot only.
    word : str
        The curve's word (``LSL``, ``S``, ...; ``T`` for a turn on the spot).
    """

    start_bin: int
    end_bin: int
    offset: tuple[int, int]
    motions: tuple[Motion, ...]
    direction: int
    word: str

    @property
    def length(self) -> float:
        """The length driven (turns on the spot count 0)."""
        return float(sum(abs(s) for k, s in self.motions if not math.isnan(k)))

    @property
    def cell_offset(self) -> tuple[int, int]:
        """The offset in cells (``y`` down the rows)."""
        return self.offset[0], -self.offset[1]

    def end_pose(self) -> tuple[float, float, float]:
        """Where the motions end from ``(0, 0, start_bin)`` (Y-up), integrated exactly."""
        x, y, th = 0.0, 0.0, self.start_bin * _D
        for kappa, s in self.motions:
            if math.isnan(kappa):
                th += s
            elif kappa == 0.0:
                x, y = x + s * math.cos(th), y + s * math.sin(th)
            else:
                t1 = th + kappa * s
                x += (math.sin(t1) - math.sin(th)) / kappa
                y -= (math.cos(t1) - math.cos(th)) / kappa
                th = t1
        return x, y, th

    # the lattice's symmetries (exact on the offsets and bins)
    def rotated(self) -> Primitive:
        """Turned by 90 degrees counter-clockwise."""
        dx, dy = self.offset
        return Primitive((self.start_bin + 4) % HEADINGS, (self.end_bin + 4) % HEADINGS,
                         (-dy, dx), self.motions, self.direction, self.word)

    def mirrored_diagonal(self) -> Primitive:
        """Mirrored about the line ``Y = X`` (heading ``theta`` to ``pi / 2 - theta``)."""
        dx, dy = self.offset
        return Primitive((4 - self.start_bin) % HEADINGS, (4 - self.end_bin) % HEADINGS,
                         (dy, dx), _mirror(self.motions), self.direction,
                         _swap(self.word))

    def mirrored_axis(self) -> Primitive:
        """Mirrored about the X axis (heading ``theta`` to ``-theta``)."""
        dx, dy = self.offset
        return Primitive((-self.start_bin) % HEADINGS, (-self.end_bin) % HEADINGS,
                         (dx, -dy), _mirror(self.motions), self.direction,
                         _swap(self.word))

    def reversed(self) -> Primitive:
        """Driven backwards from its end to its start (same curve, pieces negated)."""
        dx, dy = self.offset
        return Primitive(self.end_bin, self.start_bin, (-dx, -dy),
                         tuple((k, -s) for k, s in reversed(self.motions)),
                         -self.direction, self.word[::-1])


def _mirror(motions: tuple[Motion, ...]) -> tuple[Motion, ...]:
    return tuple((k, -s) if math.isnan(k) else (-k + 0.0, s) for k, s in motions)


def _swap(word: str) -> str:
    return word.translate(str.maketrans("LR", "RL"))


@dataclass
class ControlSet:
    """The primitives of one kinematics and radius, for all 16 start bins.

    ``by_bin[b]`` are the indices of the primitives that start at bin ``b``.
    """

    kinematics: str
    radius: float
    headings: int
    primitives: tuple[Primitive, ...]
    by_bin: tuple[tuple[int, ...], ...]
    _samples: dict[tuple[float, float], tuple[list[NDArray[np.float64]], NDArray[np.float64],
                                              list[NDArray[np.float64]]]] \
        = field(default_factory=dict, repr=False)
    _lock: Any = field(default_factory=threading.Lock, repr=False)

    def __len__(self) -> int:
        return len(self.primitives)

    def samples(self, step: float, rho: float
                ) -> tuple[list[NDArray[np.float64]], NDArray[np.float64]]:
        """Each primitive's collision samples, and each one's reach.

        The samples are from ``(0, 0, start_bin)`` (Y-up, the start left out:
        :func:`~navlab.planners.pose._common.motion_poses`); the reach is the farthest
        sample from the start. Computed once per ``(step, rho)`` (the last 8 kept).
        """
        up, reach, _cells = self._sampled(step, rho)
        return up, reach

    def cell_samples(self, step: float, rho: float) -> list[NDArray[np.float64]]:
        """:meth:`samples` in cells (``y`` down the rows), to translate by a cell."""
        return self._sampled(step, rho)[2]

    def _sampled(self, step: float, rho: float) -> tuple[
            list[NDArray[np.float64]], NDArray[np.float64], list[NDArray[np.float64]]]:
        k = (float(step), float(rho))
        got = self._samples.get(k)
        if got is None:
            with self._lock, one_time():
                got = self._samples.get(k)
                if got is None:
                    up, cells = [], []
                    for p in self.primitives:
                        s = motion_poses((0.0, 0.0, p.start_bin * _D), list(p.motions), step,
                                         rho)
                        c = PoseQuery.cells(s)
                        s.setflags(write=False)
                        c.setflags(write=False)
                        up.append(s)
                        cells.append(c)
                    reach = np.array([float(np.hypot(s[:, 0], s[:, 1]).max()) if len(s)
                                      else 0.0 for s in up])
                    reach.setflags(write=False)
                    while len(self._samples) >= 8:
                        del self._samples[next(iter(self._samples))]
                    got = self._samples[k] = (up, reach, cells)
        return got

    def costs(self, q: PoseQuery, w: dict[str, float]) -> NDArray[np.float64]:
        """Each primitive's cost (its motions', from standstill: no cusp inside one)."""
        return np.array([_cost(q, list(p.motions), 0.0, w)[0] for p in self.primitives])


_CONTROL_SETS: dict[tuple[str, float, int], ControlSet] = {}
_BUILD_LOCK = threading.Lock()
#: the control sets kept (the most recently built; a server asked for many radii keeps
#: no more than these)
KEEP_SETS = 16


def control_set(kinematics: str, radius: float, headings: int = HEADINGS) -> ControlSet:
    """The control set of ``kinematics`` at turning radius ``radius`` (built once, kept).

    The :data:`KEEP_SETS` most recently built are kept.

    Examples
    --------
    >>> cs = control_set("car-forward", 2.0)
    >>> cs is control_set("car-forward", 2.0), len(cs.by_bin)
    (True, 16)
    >>> sorted({p.end_bin for p in cs.primitives if p.start_bin == 0})
    [0, 1, 2, 4, 12, 14, 15]
    """
    if headings != HEADINGS:
        raise InvalidOption(f"headings must be {HEADINGS} for lattice; got {headings!r}")
    key = (kinematics, 0.0 if kinematics == "diff" else float(radius), headings)
    cs = _CONTROL_SETS.get(key)
    if cs is None:
        with _BUILD_LOCK, one_time():
            cs = _CONTROL_SETS.get(key)
            if cs is None:
                prims = (_diff_set() if kinematics == "diff"
                         else _car_set(float(radius), reverse=kinematics == "car"))
                by_bin = tuple(tuple(i for i, p in enumerate(prims) if p.start_bin == b)
                               for b in range(HEADINGS))
                cs = _CONTROL_SETS[key] = ControlSet(kinematics, key[1], headings,
                                                     tuple(prims), by_bin)
                while len(_CONTROL_SETS) > KEEP_SETS:   # the oldest first (dicts keep order)
                    del _CONTROL_SETS[next(iter(_CONTROL_SETS))]
    return cs


def _offsets(window: int) -> list[tuple[float, int, int]]:
    out = [(math.hypot(dx, dy), dx, dy) for dx in range(-window, window + 1)
           for dy in range(-window, window + 1) if (dx, dy) != (0, 0)
           and math.hypot(dx, dy) <= window]
    out.sort(key=lambda t: (t[0], math.atan2(t[2], t[1])))
    return out


def _curve(b: int, c: int, dx: int, dy: int, radius: float, car: bool) -> tuple[
        float, tuple[Motion, ...], str] | None:
    """The Dubins curve from bin ``b`` at the origin to bin ``b + c`` at ``(dx, dy)``.

    ``None`` unless it is simple (see the module's notes).
    """
    from navlab.curves import dubins, reeds_shepp

    a, e = (0.0, 0.0, b * _D), (float(dx), float(dy), (b + c) * _D)
    # the Reeds-Shepp curve when it drives forward only: then it is the Dubins curve too
    # (and sturdier where a Dubins word's square root lands a rounding error below 0)
    cv = reeds_shepp(a, e, radius)
    if any(s < -1e-12 for _k, s in cv.segments):
        if car:
            return None                           # reversing would be shorter
        cv = dubins(a, e, radius)
    d = math.hypot(dx, dy)
    length = cv.length
    if length > 1.5 * d + 1e-9:
        return None
    motions: list[Motion] = []
    word = ""
    for kind, s in cv.segments:
        if s <= 1e-12:
            continue
        if kind == "S":
            motions.append((0.0, s))
        else:
            turn = s / radius
            side = 1.0 if kind == "L" else -1.0
            if c != 0 and side * c < 0:
                return None                       # counter-steer
            if c == 0 and turn > _D + 1e-9:
                return None
            motions.append((side / radius, s))
        word += kind
    return length, tuple(motions), word


def _select(b: int, c: int, radius: float, car: bool, half: str | None) -> list[Primitive]:
    """The shortest simple forward curves from bin ``b`` turning ``c`` bins.

    ``half``: keep only ends on one side (``"axis"``: ``dY >= 0``; ``"diagonal"``:
    ``dY >= dX``), for the bins that are their own mirror image.
    """
    keep = _KEEP[abs(c)]
    window = math.ceil(3.0 * max(radius, 2.0))
    pool: list[tuple[float, float, int, int, tuple[Motion, ...], str]] = []
    for d, dx, dy in _offsets(window):
        if sum(1 for p in pool if p[0] <= d) >= keep + 3:
            break                                 # none farther can be shorter
        if (half == "axis" and dy < 0) or (half == "diagonal" and dy < dx):
            continue
        if dx * math.cos(b * _D) + dy * math.sin(b * _D) <= 0:
            continue                              # not ahead
        if c == 0 and any(_multiple(dx, dy, (p[2], p[3])) for p in pool):
            continue                              # a line or S-curve driven twice
        got = _curve(b, c, dx, dy, radius, car)
        if got is not None:
            pool.append((round(got[0], 9), math.atan2(dy, dx), dx, dy, got[1], got[2]))
    pool.sort(key=lambda p: p[:2])
    out: list[Primitive] = []
    for _length, _angle, dx, dy, motions, word in pool:
        if len(out) == keep:
            break
        out.append(Primitive(b, (b + c) % HEADINGS, (dx, dy), motions, 1, word))
    return out


def _multiple(dx: int, dy: int, of: tuple[int, int]) -> bool:
    """Whether ``(dx, dy)`` is ``k * of`` for an integer ``k >= 2``."""
    ox, oy = of
    if dx * oy != dy * ox:
        return False
    k = dx // ox if ox else dy // oy
    return k >= 2 and (k * ox, k * oy) == (dx, dy)


def _car_set(radius: float, *, reverse: bool) -> list[Primitive]:
    """The forward (and, for ``car``, reverse) primitives of all 16 bins."""
    car = reverse
    octant: list[Primitive] = []
    for b, half in ((0, "axis"), (2, "diagonal")):
        own = _select(b, 0, radius, car, half)
        for c in sorted(_KEEP)[1:]:
            own += _select(b, c, radius, car, None)
        mirror = Primitive.mirrored_axis if b == 0 else Primitive.mirrored_diagonal
        octant += own + [m for m in map(mirror, own) if m not in own]
    one: list[Primitive] = []
    for c in sorted(_KEEP):
        one += _select(1, c, radius, car, None)
        if c:
            one += _select(1, -c, radius, car, None)
    quadrant = octant + one + [p.mirrored_diagonal() for p in one]
    forward = list(quadrant)
    turned = quadrant
    for _ in range(3):
        turned = [p.rotated() for p in turned]
        forward += turned
    forward.sort(key=lambda p: p.start_bin)
    if not reverse:
        return forward
    return forward + [p.reversed() for p in forward]


def _diff_set() -> list[Primitive]:
    """Lines to each bin's nearest lattice neighbour (both ways), turns by one bin."""
    out: list[Primitive] = []
    quadrant = []
    for b, (dx, dy) in enumerate(((1, 0), (2, 1), (1, 1), (1, 2))):
        delta = math.atan2(dy, dx) - b * _D
        length = math.hypot(dx, dy)
        for sign in (1, -1):
            m: tuple[Motion, ...] = ((0.0, sign * length),)
            if abs(delta) > 1e-12:
                m = ((math.nan, delta), *m, (math.nan, -delta))
            quadrant.append(Primitive(b, b, (sign * dx, sign * dy), m, sign,
                                      "S" if len(m) == 1 else "TST"))
    turned = quadrant
    lines = list(quadrant)
    for _ in range(3):
        turned = [p.rotated() for p in turned]
        lines += turned
    for b in range(HEADINGS):
        out += [p for p in lines if p.start_bin == b]
        for s in (1, -1):
            out.append(Primitive(b, (b + s) % HEADINGS, (0, 0), ((math.nan, s * _D),), 0, "T"))
    return out


def _mod(v: float) -> float:
    """``v`` in ``[0, 2 pi)``; a rounding error below 0 is 0."""
    m = v % _TAU
    return 0.0 if m >= _TAU - 1e-9 else m


def _dubins_length(p: tuple[float, float, float], g: tuple[float, float, float],
                   radius: float) -> float:
    """The Dubins length from ``p`` to ``g``.

    The six words of :mod:`navlab.curves.dubins`, a word whose square root lands a
    rounding error below 0 taken as existing (a quarter circle between lattice states).
    """
    dx, dy = g[0] - p[0], g[1] - p[1]
    d = math.hypot(dx, dy) / radius
    phi = math.atan2(dy, dx) if d > 0 else 0.0
    a, b = _mod(p[2] - phi), _mod(g[2] - phi)
    sa, sb, ca, cb = math.sin(a), math.sin(b), math.cos(a), math.cos(b)
    cab = math.cos(a - b)
    tol = -1e-9
    best = math.inf
    p2 = 2.0 + d * d - 2.0 * cab + 2.0 * d * (sa - sb)                          # LSL
    if p2 >= tol:
        th = math.atan2(cb - ca, d + sa - sb)
        best = min(best, _mod(th - a) + math.sqrt(max(p2, 0.0)) + _mod(b - th))
    p2 = 2.0 + d * d - 2.0 * cab + 2.0 * d * (sb - sa)                          # RSR
    if p2 >= tol:
        th = math.atan2(ca - cb, d - sa + sb)
        best = min(best, _mod(a - th) + math.sqrt(max(p2, 0.0)) + _mod(th - b))
    p2 = -2.0 + d * d + 2.0 * cab + 2.0 * d * (sa + sb)                         # LSR
    if p2 >= tol:
        pp = math.sqrt(max(p2, 0.0))
        th = math.atan2(-ca - cb, d + sa + sb) - math.atan2(-2.0, pp)
        best = min(best, _mod(th - a) + pp + _mod(th - b))
    p2 = -2.0 + d * d + 2.0 * cab - 2.0 * d * (sa + sb)                         # RSL
    if p2 >= tol:
        pp = math.sqrt(max(p2, 0.0))
        th = math.atan2(ca + cb, d - sa - sb) - math.atan2(2.0, pp)
        best = min(best, _mod(a - th) + pp + _mod(b - th))
    c = (6.0 - d * d + 2.0 * cab + 2.0 * d * (sa - sb)) / 8.0                   # RLR
    if abs(c) <= 1.0 - tol:
        pp = _mod(_TAU - math.acos(max(-1.0, min(1.0, c))))
        t = _mod(a - math.atan2(ca - cb, d - sa + sb) + pp / 2.0)
        best = min(best, t + pp + _mod(a - b - t + pp))
    c = (6.0 - d * d + 2.0 * cab + 2.0 * d * (sb - sa)) / 8.0                   # LRL
    if abs(c) <= 1.0 - tol:
        pp = _mod(_TAU - math.acos(max(-1.0, min(1.0, c))))
        t = _mod(-a - math.atan2(ca - cb, d + sa - sb) + pp / 2.0)
        best = min(best, t + pp + _mod(b - a - t + pp))
    return best * radius


def _warm(problem: Problem, **options: Any) -> None:
    lattice(problem, **options)
    lattice(problem, kinematics="diff", min_turn_radius=0)


def lattice(problem: Problem, *, budget: Budget | None = None, record: bool = False,
            kinematics: str = "car", min_turn_radius: Any = "auto", footprint: Any = None,
            headings: int = HEADINGS, start_heading: Any = None, goal_heading: Any = None,
            start_pose: Any = None, goal_pose: Any = None, reverse_penalty: float = 2.0,
            direction_change_penalty: float = 2.0, steering_penalty: float = 1.05,
            rotation_penalty: float = 1.0, check_step: float = 0.5,
            max_expansions: int | None = None) -> PlanResult:
    """A* over a state lattice of 16 headings (see the module's notes).

    Parameters
    ----------
    problem : Problem
        The map and the start and goal cells (the poses' positions, unless
        ``start_pose`` / ``goal_pose`` give them).
    kinematics : {"car", "car-forward", "diff"}
    min_turn_radius : float or "auto"
        The least turning radius, cells (``auto``: 2 cells, or 1.5 times the footprint's
        circumscribed radius when larger); not used by ``diff``.
    footprint : Footprint or str, optional
        In cells (``rect:LENGTH,WIDTH[,X_OFFSET]``, ...); default a point.
    headings : int
        Must be 16 (the primitives are precomputed for 16 bins).
    start_heading, goal_heading : float, optional
        Radians, counter-clockwise as drawn. Default: the start faces the goal; any
        heading at the goal.
    start_pose, goal_pose : (x, y, theta), optional
        Continuous poses (cells, radians) instead of the problem's cells.
    reverse_penalty, steering_penalty : float
        Multipliers (>= 1) of the length driven in reverse, and on arcs.
    direction_change_penalty, rotation_penalty : float
        Cells added per cusp, and per radian turned on the spot (``diff``).
    check_step : float
        The most any point of the footprint moves between two collision tests (cells).
    max_expansions : int, optional
        Expansions at most (or the budget's).

    Examples
    --------
    >>> from navlab import GridMap, Problem
    >>> occ = np.zeros((20, 30), bool); occ[8:12, 10:20] = True
    >>> r = lattice(Problem(GridMap.from_occupancy(occ), (2, 10), (27, 10)),
    ...             min_turn_radius=4.0, start_heading=0.0, goal_heading=0.0)
    >>> r.found, r.poses.shape[1], r.poses[-1].round(6).tolist()
    (True, 3, [27.0, 10.0, 0.0])
    >>> r.stats["min_turn_radius"] >= 4.0 - 1e-9, r.stats["primitives"]
    (True, 336)
    """
    algorithm = "lattice"
    t0 = Stopwatch()
    warm_on_tiny("lattice", _warm, min_turn_radius=2.0)
    k_bins = check_int("headings", headings, low=4)
    if k_bins != HEADINGS:
        raise InvalidOption(f"headings must be {HEADINGS} for lattice (its primitives are "
                            f"precomputed for 16 heading bins); got {k_bins}")
    w = {"reverse_penalty": check_number("reverse_penalty", reverse_penalty, low=1.0,
                                         strict=False),
         "steering_penalty": check_number("steering_penalty", steering_penalty, low=1.0,
                                          strict=False),
         "direction_change_penalty": check_number("direction_change_penalty",
                                                  direction_change_penalty, strict=False),
         "rotation_penalty": check_number("rotation_penalty", rotation_penalty, strict=False)}
    q = PoseQuery.build(problem, kinematics=kinematics, min_turn_radius=min_turn_radius,
                        footprint=footprint, headings=headings, start_heading=start_heading,
                        goal_heading=goal_heading, start_pose=start_pose,
                        goal_pose=goal_pose, check_step=check_step)
    limit = math.inf
    if max_expansions is not None:
        limit = check_number("max_expansions", max_expansions)
    if budget is not None and budget.max_expansions is not None:
        limit = min(limit, float(budget.max_expansions))
    deadline = math.inf
    if budget is not None and budget.time_limit is not None:
        deadline = time.perf_counter() + float(budget.time_limit)
    cancel = budget.cancel if budget is not None else None

    cs = control_set(q.kinematics, q.radius)
    prims = cs.primitives
    rho = q.rho
    _up, reach = cs.samples(q.step, rho)
    samples = cs.cell_samples(q.step, rho)         # in cells, to translate by a cell
    pad = 0.5 * q.step                             # as PoseQuery.samples_free
    pcost = cs.costs(q, w).tolist()
    pdir = [p.direction for p in prims]
    pdx = [p.offset[0] for p in prims]
    pdy = [-p.offset[1] for p in prims]          # in cells (rows down)
    pend = [p.end_bin for p in prims]
    margin = (reach + rho + 0.5 * q.step + 1e-9).tolist()
    moving = [p.length for p in prims if p.length > 0]
    plen = float(np.mean(moving)) if moving else 1.0
    dcp = w["direction_change_penalty"]

    options: dict[str, Any] = {
        "kinematics": q.kinematics, "min_turn_radius": q.radius, "footprint": q.footprint.spec,
        "headings": HEADINGS, "start_heading": q.start[2],
        "goal_heading": None if q.goal_heading_free else q.goal[2],
        "start_pose": list(q.start),
        "goal_pose": [q.goal[0], q.goal[1], None if q.goal_heading_free else q.goal[2]], **w,
        "check_step": q.step}
    notes = moves_note(problem, algorithm)
    if problem.grid.has_cost:
        notes += (f"{algorithm} plans by length; the map's cell costs are not in its "
                  "search (the reported cost is their line integral along the path)",)
    field2d, _ = _lower_bounds(q)
    H, W = field2d.shape
    K = HEADINGS
    clear = q.clear

    start_up, goal_up = q.up(q.start), q.up(q.goal)
    goals_up = [goal_up] if not q.goal_heading_free else [
        (goal_up[0], goal_up[1], wrap(k * _D)) for k in range(K)]
    free_goals = [gp for gp in goals_up if not q.collides(np.array([q.up(gp)]))[0]]
    goal_arr = np.array(free_goals, dtype=np.float64).reshape(-1, 3)

    def curve_lengths(pose: tuple[float, float, float]) -> list[float]:
        """The curve's length without obstacles to each goal pose (Y-up)."""
        if q.kinematics == "car":
            from navlab.curves import reeds_shepp_lengths

            return [float(v) for v in reeds_shepp_lengths(pose, goal_arr, q.radius)]
        if q.kinematics == "car-forward":
            return [_dubins_length(pose, gp, q.radius) for gp in free_goals]
        return [math.hypot(pose[0] - gp[0], pose[1] - gp[1]) for gp in free_goals]

    def on_lattice(x: float, y: float) -> bool:
        return abs(x - round(x)) < 1e-9 and abs(y - round(y)) < 1e-9

    def bin_of(th: float) -> int | None:
        b = round(th / _D)
        return b % K if abs(wrap(th - b * _D)) < 1e-9 else None

    goal_keys: dict[int, tuple[float, float, float]] = {}
    if on_lattice(q.goal[0], q.goal[1]):
        gx, gy = round(q.goal[0]), round(q.goal[1])
        for gp in free_goals:
            gb = bin_of(gp[2])
            if gb is not None and 0 <= gx < W and 0 <= gy < H:
                goal_keys[(gy * W + gx) * K + gb] = gp

    nodes: list[Node] = []

    def result(status: PlanStatus, last: int = -1, tail: list[Motion] | None = None,
               end: tuple[float, float, float] | None = None, expanded: int = 0,
               generated: int = 0, frontier: int = 0, tried: int = 0) -> PlanResult:
        cells = d = None
        arc = 0.0
        rmin = math.inf
        if status is PlanStatus.FOUND and end is not None:
            chain = []
            i = last
            while i >= 0:
                chain.append(i)
                i = nodes[i][4]
            chain.reverse()
            pieces: list[tuple[tuple[float, float, float], list[Motion]]] = []
            for j in chain[1:]:
                seg = nodes[j][5]
                par = nodes[nodes[j][4]]
                pieces.append(((par[0], par[1], par[2]),
                               list(prims[seg].motions) if isinstance(seg, int) else seg))
            if tail:
                here = nodes[last]
                pieces.append(((here[0], here[1], here[2]), tail))
            up_parts = [np.array([start_up])]
            dir_parts = [np.zeros(1, dtype=np.int8)]
            for pose, motions in pieces:
                for kappa, s in motions:
                    p = motion_poses(pose, [(kappa, s)], q.step, rho)
                    if len(p) == 0:
                        continue
                    up_parts.append(p)
                    spot = math.isnan(kappa)
                    dir_parts.append(np.full(len(p), 0 if spot else (1 if s > 0 else -1),
                                             dtype=np.int8))
                    pose = (float(p[-1, 0]), float(p[-1, 1]), float(p[-1, 2]))
                    if spot:
                        rmin = 0.0
                    else:
                        arc += abs(s)
                        if kappa != 0.0:
                            rmin = min(rmin, 1.0 / abs(kappa))
            cells = q.cells(np.concatenate(up_parts))
            cells[:, 2] = np.mod(cells[:, 2] + math.pi, _TAU) - math.pi
            cells[-1] = q.up(end)
            cells[-1, 2] = wrap(cells[-1, 2])
            d = np.concatenate(dir_parts)
            # on the spot: the direction driven last (or next; forward if none)
            for order in (range(1, len(d)), range(len(d) - 2, -1, -1)):
                for k in order:
                    if d[k] == 0:
                        d[k] = d[k - 1] if order.step == 1 else d[k + 1]
            d[d == 0] = 1
            cells.setflags(write=False)
            d.setflags(write=False)
        rm = None
        if record and nodes:
            pts = np.array([[n[0], -n[1]] for n in nodes], dtype=np.float64).reshape(-1, 2)
            edges = np.array([[n[4], i] for i, n in enumerate(nodes) if n[4] >= 0],
                             dtype=np.int64).reshape(-1, 2)
            rm = Roadmap("tree", pts, edges)
        stats = pose_stats(q, arc, rmin, {"analytic_expansions": tried,
                                          "primitive_length": plen, "primitives": len(cs)})
        from navlab.cspace.validity import ValidityChecker

        checker = ValidityChecker(problem.grid) if problem.grid.has_cost else None
        r = waypoint_result(algorithm, problem, checker, status,
                            None if cells is None else cells[:, :2], t0=t0, options=options,
                            notes=notes, expanded=expanded, generated=generated,
                            max_frontier=frontier, stats=stats, roadmap=rm)
        if cells is not None:
            r.__dict__["poses"] = cells
            r.__dict__["directions"] = d
        return r

    def h2d(ix: int, iy: int) -> float:
        return float(field2d[iy, ix]) if 0 <= ix < W and 0 <= iy < H else math.inf

    sx, sy = round(q.start[0]), round(q.start[1])
    if not math.isfinite(h2d(sx, sy)) or not free_goals:
        return result(PlanStatus.NO_PATH)
    for gp in free_goals:          # the trivial query: already there
        if (math.hypot(gp[0] - start_up[0], gp[1] - start_up[1]) < 1e-9
                and abs(wrap(gp[2] - start_up[2])) < 1e-9):
            nodes.append((*start_up, 0.0, -1, None, 0.0, -1))
            return result(PlanStatus.FOUND, 0, [], gp)

    def heuristic(i: int) -> float:
        """The heuristic of node ``i``: the larger of the curve's length and the 2D distance."""
        x, y_up, th = nodes[i][:3]
        return max(min(curve_lengths((x, y_up, th))), h2d(round(x), round(-y_up)))

    start_bin = bin_of(start_up[2])
    start_on = on_lattice(q.start[0], q.start[1]) and start_bin is not None
    k0 = (sy * W + sx) * K + start_bin if start_on and start_bin is not None else -1
    nodes.append((*start_up, 0.0, -1, None, 0.0, k0))
    best: dict[int, float] = {k0: 0.0}
    closed: set[int] = set()
    # (f, tie, node, whether h is the full heuristic or only the 2D part, a lower bound
    # of it: the curve's length is computed when the node is first popped, and the node
    # pushed back if that raises its f)
    heap: list[tuple[float, int, int, bool]] = [(heuristic(0), 0, 0, True)]
    counter = 1
    expanded = generated = frontier = tried = 0
    status = PlanStatus.NO_PATH
    next_try = 0
    near = 4.0 * max(q.radius, 2.0)
    tries = 1 if not q.goal_heading_free else 3

    # the cheapest finished path so far: (cost, node, the curve from it, the goal pose)
    final: list[Any] = [math.inf, -1, [], goal_up]

    def connect(i: int, here: tuple[float, float, float], g: float, last_dir: float) -> None:
        """Analytic expansion from node ``i``: the curves to the goal, kept if cheaper."""
        lengths = curve_lengths(here)
        for j in sorted(range(len(lengths)), key=lengths.__getitem__)[:tries]:
            goal = free_goals[j]
            if g + lengths[j] >= final[0]:
                continue                   # cannot be cheaper
            motions = _curve_motions(q, here, goal, w, last_dir)
            if motions is None:
                continue
            total = g + _cost(q, motions, last_dir, w)[0]
            if total >= final[0]:
                continue
            if not q.samples_free(motion_poses(here, motions, q.step, rho)):
                continue
            final[:] = [total, i, motions, goal]

    def found() -> PlanResult:
        return result(PlanStatus.FOUND, final[1], final[2], final[3], expanded, generated,
                      frontier, tried)

    while heap:
        if expanded >= limit:
            status = PlanStatus.EXPANSION_LIMIT
            break
        if deadline != math.inf and time.perf_counter() >= deadline:
            status = PlanStatus.TIME_LIMIT
            break
        if cancel is not None and cancel():
            status = PlanStatus.CANCELLED
            break
        frontier = max(frontier, len(heap))
        f, _, i, exact = heapq.heappop(heap)
        if final[0] <= _SLACK * f + 1e-9:  # no open state can lead to a much cheaper path
            return found()
        x, y_up, th, g, _parent, _seg, last_dir, k = nodes[i]
        if k >= 0:
            if k in closed:
                continue
            if not exact:
                f_full = g + heuristic(i)
                if f_full > f + 1e-12:
                    heapq.heappush(heap, (f_full, counter, i, True))
                    counter += 1
                    continue
            closed.add(k)
        expanded += 1
        if k in goal_keys:                 # reached on the lattice: the best of them
            if g < final[0]:
                final[:] = [g, i, [], goal_keys[k]]
            return found()
        here = (x, y_up, th)
        h_here = f - g
        if h_here <= near or expanded >= next_try:
            tried += 1
            connect(i, here, g, last_dir)
            if final[0] <= _SLACK * f + 1e-9:
                return found()
            next_try = expanded + max(1, int(h_here / plen))
        # children: (key, cell x, cell y, bin, cost, direction, segment)
        kids: list[tuple[int, int, int, int, float, float, Any]] = []
        if k >= 0:
            ix, iy = round(x), round(-y_up)
            b = k % K
            room = float(clear[iy, ix])
            test: list[int] = []            # the children whose samples need the test
            for j in cs.by_bin[b]:
                cx, cy = ix + pdx[j], iy + pdy[j]
                if not (0 <= cx < W and 0 <= cy < H):
                    continue
                ck = (cy * W + cx) * K + pend[j]
                if ck in closed:
                    continue
                pd = pdir[j]
                g2 = g + pcost[j] + (dcp if pd and last_dir and pd != last_dir else 0.0)
                if g2 >= best.get(ck, math.inf) - 1e-12:
                    continue
                if room <= margin[j]:
                    test.append(len(kids))
                kids.append((ck, cx, cy, pend[j], g2, pd if pd else last_dir, j))
            if test:                        # one exact test of all their samples
                parts = [samples[kids[t][6]] for t in test]
                hit = q.collides(np.concatenate(parts) + np.array([x, -y_up, 0.0]), pad=pad)
                starts = np.cumsum([0] + [len(p) for p in parts[:-1]])
                bad = {test[t] for t, h in enumerate(np.logical_or.reduceat(hit, starts))
                       if h}
                if bad:
                    kids = [kd for t, kd in enumerate(kids) if t not in bad]
            for kd in kids:
                best[kd[0]] = kd[4]
        else:                              # the off-lattice start: curves to the lattice
            b0 = round(th / _D) % K
            targets = {(sx, sy, b0)}
            for j in cs.by_bin[b0]:
                targets.add((sx + pdx[j], sy + pdy[j], pend[j]))
            for cx, cy, cb in sorted(targets):
                if not (0 <= cx < W and 0 <= cy < H):
                    continue
                ck = (cy * W + cx) * K + cb
                motions = _curve_motions(q, here, (float(cx), float(-cy), cb * _D), w, 0.0)
                if not motions:
                    continue
                c2, nd = _cost(q, motions, 0.0, w)
                if c2 >= best.get(ck, math.inf) - 1e-12:
                    continue
                if not q.samples_free(motion_poses(here, motions, q.step, rho)):
                    continue
                best[ck] = c2
                kids.append((ck, cx, cy, cb, c2, nd, motions))
        for ck, cx, cy, cb, g2, nd, seg in kids:
            h2 = float(field2d[cy, cx])
            if not math.isfinite(h2):
                continue
            nodes.append((float(cx), float(-cy), cb * _D, g2, i, seg, nd, ck))
            heapq.heappush(heap, (g2 + h2, counter, len(nodes) - 1, False))
            counter += 1
            generated += 1
            if ck in goal_keys and g2 < final[0]:
                final[:] = [g2, len(nodes) - 1, [], goal_keys[ck]]
    if final[1] >= 0:
        if heap:
            notes += (f"the budget ran out before the path was shown within "
                      f"{round(100 * (_SLACK - 1))}% of the lattice's best",)
        return found()
    if status is PlanStatus.NO_PATH:
        notes += ("no state of the lattice reaches the goal (the lattice planner is "
                  "complete only to its resolution: try a smaller min_turn_radius)",)
    return result(status, expanded=expanded, generated=generated, frontier=frontier,
                  tried=tried)


register(PlannerSpec(
    name="lattice", func=lattice,
    summary="State lattice: A* over precomputed (x, y, theta) primitives, 16 headings; "
            "resolution-optimal over its lattice (within 10%)",
    family="pose", complete=False, optimality="never", is_optimal=lambda p, o: False,
    continuous=True,
    options={"kinematics": "car", "min_turn_radius": "auto", "footprint": None,
             "headings": HEADINGS, "start_heading": None, "goal_heading": None,
             "start_pose": None, "goal_pose": None, "reverse_penalty": 2.0,
             "direction_change_penalty": 2.0, "steering_penalty": 1.05,
             "rotation_penalty": 1.0, "check_step": 0.5, "max_expansions": None},
))
