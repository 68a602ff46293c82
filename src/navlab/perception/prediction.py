r"""Where the moving obstacles will be: the predictions the controllers plan against.

A :class:`Moving` holds ``k`` discs as seen at time ``t``: centre, velocity and radius,
each predicted at **constant velocity** with a radius that **grows with the time
ahead**, ``radius + growth * tau`` at ``tau`` seconds after ``t`` (the uncertainty of
the prediction, as a disc; a linear bound, so that the controllers can check a curve
against a moving disc in closed form). It is plain arrays, the same for every source:

* :class:`TrackedPredictor`: from the :class:`~navlab.perception.tracking.Tracker`'s
  confirmed tracks that move (the robot's own estimate: what a real robot has);
* :class:`OraclePredictor`: from the truth of a world (any object with
  ``moving_truth(t)``), for ablations (perfect knowledge against tracking): the true
  centres and velocities, the true radii, no growth.

Any object with ``predict(t) -> Moving`` is a predictor (:class:`Predictor`): a
controller never knows which one the navigator holds.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any, Protocol

import numpy as np
from numpy.typing import NDArray

from navlab.core.errors import InvalidOption

__all__ = ["PREDICTIONS", "Moving", "OraclePredictor", "Predictor", "TrackedPredictor"]

#: The predictions a scenario may ask for (``perception.prediction``).
PREDICTIONS = ("tracked", "oracle", "none")


@dataclass(frozen=True, eq=False)
class Moving:
    """Moving obstacles predicted from time ``t`` at constant velocity.

    ``len(moving)`` is the number of obstacles.

    Attributes
    ----------
    t : float
        Seconds: the time the positions are for.
    ids : ndarray of int64, shape (k,)
        Identities (a track's id; the obstacle's index from 1 for the oracle).
    xy : ndarray of float64, shape (k, 2)
        Centres at ``t``, metres.
    v : ndarray of float64, shape (k, 2)
        Velocities, m/s.
    radius : ndarray of float64, shape (k,)
        Radii at ``t``, metres.
    growth : ndarray of float64, shape (k,)
        m/s: the radius ``tau`` seconds ahead is ``radius + growth * tau``.

    Examples
    --------
    >>> m = Moving(0.0, np.array([1]), np.array([[1.0, 2.0]]), np.array([[0.5, 0.0]]),
    ...            np.array([0.3]), np.array([0.05]))
    >>> xy, r = m.at(2.0)
    >>> xy.tolist(), r.round(6).tolist()
    ([[2.0, 2.0]], [0.4])
    >>> len(Moving.empty(1.5)), Moving.empty(1.5).t
    (0, 1.5)
    """

    t: float
    ids: NDArray[np.int64]
    xy: NDArray[np.float64]
    v: NDArray[np.float64]
    radius: NDArray[np.float64]
    growth: NDArray[np.float64]

    @classmethod
    def empty(cls, t: float = 0.0) -> Moving:
        """No moving obstacle."""
        return cls(float(t), np.zeros(0, np.int64), np.zeros((0, 2)), np.zeros((0, 2)),
                   np.zeros(0), np.zeros(0))

    def __len__(self) -> int:
        return int(self.ids.shape[0])

    def replace(self, **changes: Any) -> Moving:
        """A copy with some fields changed."""
        return replace(self, **changes)

    def at(self, tau: float) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Centres ``(k, 2)`` and grown radii ``(k,)`` ``tau`` seconds after :attr:`t`."""
        return self.xy + tau * self.v, self.radius + tau * self.growth

    def to_list(self) -> list[dict[str, Any]]:
        """One dict per obstacle (``id, x, y, vx, vy, radius, growth``), for JSON."""
        return [{"id": int(i), "x": round(float(p[0]), 6), "y": round(float(p[1]), 6),
                 "vx": round(float(u[0]), 6), "vy": round(float(u[1]), 6),
                 "radius": round(float(r), 6), "growth": round(float(g), 6)}
                for i, p, u, r, g in zip(self.ids, self.xy, self.v, self.radius, self.growth,
                                         strict=True)]


class Predictor(Protocol):
    """Anything that predicts the moving obstacles at a time."""

    def predict(self, t: float) -> Moving:  # pragma: no cover - a protocol
        """The moving obstacles at ``t`` (s)."""
        ...


class TrackedPredictor:
    """Predictions from a tracker's confirmed tracks that move.

    Parameters
    ----------
    tracker : Tracker
        Updated by its owner (the navigator) before each :meth:`predict`.
    horizon : float, default 3.0
        Seconds over which ``growth`` bounds the tracker's own two-sigma growth of the
        predicted position (:meth:`Tracker.predict`): ``growth`` is the least slope
        with ``radius + growth * tau >= grown radius`` at ``tau = horizon / 4, ..., horizon``.
    min_speed : float, default 0.1
        m/s. A track counts as moving when its speed is at least this and at least
        twice the standard deviation of its speed estimate; slower ones (an unmapped
        box, a person standing) are left to the known map.
    max_growth : float, default 0.3
        m/s, a cap on ``growth``: far ahead the prediction says little, and an
        unbounded disc would block every way.
    min_travel : float, default 0.5
        Metres. A track counts as moving only once its centre is also this far (and
        at least one and a half of its radii) from where it was born: an
        unmapped box seen from a robot driving past seems to move as its visible
        faces change, by a fraction of its size; it must stay in the known map, as a
        wall.
    stand_time : float, default 2.0
        Seconds. A track found moving that then stands (its speed below ``min_speed``
        or not sure) this long is left to the known map again: a person who stops is an
        obstacle like any other, and what was taken for a mover (an obstacle put down in
        free space, whose visible face slid as the robot drove past) goes into the map
        as a wall. Its origin becomes where it stands (:meth:`restarted` tells the
        perception pipeline, which counts its evidence anew from then), and it counts
        as moving again on the same tests as a new track.

    Examples
    --------
    >>> from navlab.core.grid import GridMap
    >>> from navlab.perception.tracking import Tracker
    >>> from navlab.robot.scan import Scan
    >>> from navlab.geometry.sweep import ray_disc_distance
    >>> grid = GridMap.from_occupancy(np.zeros((40, 40), bool), resolution=0.1)
    >>> tracker = Tracker.from_grid(grid)
    >>> angles = np.linspace(-np.pi, np.pi, 360, endpoint=False)
    >>> predictor = TrackedPredictor(tracker)
    >>> for k in range(30):
    ...     r = ray_disc_distance((2.0, 1.0), angles, [(1.0 + 0.05 * k, 2.5)], [0.3])
    ...     _ = tracker.update(Scan((2.0, 1.0), 0.0, angles, r, 3.0), 0.1 * k)
    ...     m = predictor.predict(0.1 * k)
    ...     if k in (5, 14, 29):
    ...         print(k, m.ids.tolist(), (m.v.round(1) + 0.0).tolist(), (m.growth > 0).tolist())
    5 [] [] []
    14 [1] [[0.5, 0.0]] [True]
    29 [1] [[0.5, 0.0]] [True]

    At ``k = 5`` the track is confirmed but not yet 0.5 m from where it was.
    """

    def __init__(self, tracker: Any, *, horizon: float = 3.0, min_speed: float = 0.1,
                 max_growth: float = 0.3, min_travel: float = 0.5,
                 stand_time: float = 2.0) -> None:
        for key, value in (("horizon", horizon), ("min_speed", min_speed),
                           ("max_growth", max_growth), ("min_travel", min_travel),
                           ("stand_time", stand_time)):
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0):
                raise InvalidOption(f"prediction option {key!r} must be a number >= 0, "
                                    f"got {value!r}")
        self.tracker = tracker
        self.horizon = float(horizon)
        self.min_speed = float(min_speed)
        self.max_growth = float(max_growth)
        self.min_travel = float(min_travel)
        self.stand_time = float(stand_time)
        self._moving: set[int] = set()                       # ids found moving
        self._still: dict[int, float] = {}   # moving ids: since when they stand
        self._restarted: list[int] = []      # ids left to the map again, not yet told
        self._entered: set[int] = set()      # ids seen where the map had seen free space
        self._entries: dict[int, int] = {}   # ... in how many scans
        self.entries_needed = 3
        self._vacated: set[int] | None = None  # ids whose birth place was seen free

    def left_its_origin(self, ids: Any) -> None:
        """Tracks whose birth place the known map has seen free since their birth, this scan.

        Without a map (``None`` ever given) every track may count as moving on
        ``min_travel`` alone; with one, only these may: the centre fitted to an unmapped
        wall's visible part lies inside the wall, where no beam passes, and the part
        seems to slide as the robot drives past; a person's birth place is free once
        they have walked on.
        """
        self._vacated = {int(i) for i in ids}

    def entered_free_space(self, ids: Any) -> None:
        """Tracks whose returns lie where the known map has seen free space since their birth.

        Something standing where the robot's beams passed after it was first seen has
        come there: a track told so in three scans needs no ``min_travel`` to count as
        moving (its speed must still pass the tests). A person walking toward the robot
        is in space its beams crossed a moment ago; an unmapped box's faces, or a wall
        put down where the robot had seen free space, are in cells no beam crossed since
        (the perception pipeline tells this from the scan that last saw each cell free,
        :meth:`~navlab.perception.known_map.KnownMap.seen_free_since`).
        """
        for i in ids:
            n = self._entries.get(int(i), 0) + 1
            self._entries[int(i)] = n
            if n >= self.entries_needed:
                self._entered.add(int(i))

    def restarted(self) -> list[int]:
        """Ids left to the known map again (they stood ``stand_time``) since last asked."""
        out, self._restarted = self._restarted, []
        return out

    def _speed_sure(self, tr: Any) -> bool:
        """Speed at least ``min_speed`` and twice its standard deviation along the velocity."""
        s = tr.speed
        if s < self.min_speed:
            return False
        ux, uy = tr.vx / s, tr.vy / s
        c = tr.cov
        var = ux * ux * c[2, 2] + 2.0 * ux * uy * c[2, 3] + uy * uy * c[3, 3]
        return bool(s >= 2.0 * math.sqrt(max(var, 0.0)))

    def _forget(self, ids: Any) -> None:
        for i in ids:
            self._moving.discard(i)
            self._still.pop(i, None)
            self._entered.discard(i)
            self._entries.pop(i, None)

    def moving_tracks(self) -> list[Any]:
        """The tracker's confirmed tracks that count as moving (see the parameters)."""
        out = []
        live = set()
        alive = set()                            # tentative ones too
        standing = []
        for tr in self.tracker.tracks:
            alive.add(tr.id)
            if not tr.confirmed:
                continue
            live.add(tr.id)
            sure = self._speed_sure(tr)
            if tr.id in self._moving:
                if sure:
                    self._still.pop(tr.id, None)
                elif tr.t - self._still.setdefault(tr.id, tr.t) >= self.stand_time:
                    standing.append(tr.id)
                    continue
                out.append(tr)
                continue
            if not sure:
                continue
            x0, y0 = tr.origin
            if tr.id not in self._entered and (
                    math.hypot(tr.x - x0, tr.y - y0) < max(self.min_travel, 1.5 * tr.radius)
                    or (self._vacated is not None and tr.id not in self._vacated)):
                continue
            self._moving.add(tr.id)
            out.append(tr)
        if standing:
            self._forget(standing)
            self.tracker.restart_origin(standing)
            self._restarted.extend(standing)
        self._forget([i for i in self._moving | set(self._still) if i not in live])
        self._entered &= live
        self._entries = {i: n for i, n in self._entries.items() if i in alive}
        return out

    def predict(self, t: float) -> Moving:
        """The moving tracks, carried from the tracker's last update to ``t``."""
        tracks = self.moving_tracks()
        if not tracks:
            return Moving.empty(t)
        k = len(tracks)
        ids = np.empty(k, np.int64)
        xy = np.empty((k, 2))
        v = np.empty((k, 2))
        rad = np.empty(k)
        growth = np.empty(k)
        q2 = float(self.tracker.params["accel_std"]) ** 2
        for n, tr in enumerate(tracks):
            lag = max(float(t) - tr.t, 0.0)
            x0, y0, r0 = self.tracker.predict(tr, lag)
            ids[n] = tr.id
            xy[n] = x0, y0
            v[n] = tr.vx, tr.vy
            rad[n] = r0
            g = 0.0
            if self.horizon > 0:
                # the tracker's two-sigma radius at lag + tau, for many tau at once
                taus = lag + self.horizon * _TAUS
                sig = _sigma_max_at(np.asarray(tr.cov, dtype=np.float64), taus, q2)
                grown = tr.radius + 2.0 * sig
                g = float(np.max((grown - r0) / (self.horizon * _TAUS)))
            growth[n] = min(max(g, 0.0), self.max_growth)
        return Moving(float(t), ids, xy, v, rad, growth)


#: fractions of the horizon at which the growth bounds the two-sigma radius
_TAUS = np.concatenate([np.geomspace(1.0 / 64.0, 1.0 / 8.0, 4), np.linspace(0.25, 1.0, 4)])


def _sigma_max_at(cov: NDArray[np.float64], taus: NDArray[np.float64],
                  q2: float) -> NDArray[np.float64]:
    """The larger standard deviation of the position ``tau`` seconds on (each ``taus``).

    Constant velocity with a white acceleration of variance ``q2`` held over the
    interval: the position block of ``F P F' + Q`` in closed form.
    """
    tau = taus
    q = 0.25 * tau ** 4 * q2
    pxx = cov[0, 0] + tau * (cov[0, 2] + cov[2, 0]) + tau * tau * cov[2, 2] + q
    pyy = cov[1, 1] + tau * (cov[1, 3] + cov[3, 1]) + tau * tau * cov[3, 3] + q
    pxy = cov[0, 1] + tau * (cov[0, 3] + cov[2, 1]) + tau * tau * cov[2, 3]
    lam = 0.5 * (pxx + pyy) + np.sqrt(0.25 * (pxx - pyy) ** 2 + pxy * pxy)
    return np.sqrt(np.maximum(lam, 0.0))


class OraclePredictor:
    """The truth: every moving obstacle's true centre, velocity and radius at ``t``.

    ``world`` is any object with ``moving_truth(t) -> (centres (k, 2), velocities
    (k, 2), radii (k,))`` (the simulator's :class:`~navlab.sim.world.World`).
    """

    def __init__(self, world: Any) -> None:
        self.world = world

    def predict(self, t: float) -> Moving:
        """The true moving obstacles at ``t``, predicted at their present velocity."""
        xy, v, rad = self.world.moving_truth(float(t))
        k = len(rad)
        return Moving(float(t), np.arange(1, k + 1, dtype=np.int64),
                      np.asarray(xy, np.float64).reshape(k, 2),
                      np.asarray(v, np.float64).reshape(k, 2),
                      np.asarray(rad, np.float64).reshape(k), np.zeros(k))
