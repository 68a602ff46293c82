r"""One scan in, the robot's picture of the world out: the known map and what moves.

:class:`Perception` is what the navigator (or a real robot's node) calls once per scan:

1. the tracker (with ``prediction: tracked``) takes the scan
   (:meth:`~navlab.perception.tracking.Tracker.update`); the predictor is told which
   tracks' birth places the map has seen free since their birth, and which stand where
   it has seen free space since (:meth:`Perception._tell_predictor`);
2. the predictor answers the moving obstacles now
   (:class:`~navlab.perception.prediction.Moving`);
3. the scan is written into the known map, except the returns of the moving
   obstacles (a tracked one's returns, or for the oracle those within
   ``2 noise + half a cell`` of a true moving disc): a person walking by leaves no
   trail of blocked cells;
4. the observed cells that the moving discs (grown by half a cell) cover now are
   cleared, and when a track is first found moving, those its disc swept from its
   birth place to where it is, so that what a moving obstacle's returns marked before
   it was known to move (while its track was tentative, or while it stood) goes again.

With ``prediction: none`` it is the known map alone, as before tracking.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import NDArray

from navlab.core.errors import InvalidOption
from navlab.perception.known_map import KnownMap
from navlab.perception.prediction import PREDICTIONS, Moving, OraclePredictor, TrackedPredictor
from navlab.robot.scan import Scan

__all__ = ["Perception"]


class Perception:
    """The known map, the tracker and the predictor, updated together from each scan.

    Parameters
    ----------
    known : KnownMap
        The robot's map (updated in place).
    prediction : {"tracked", "oracle", "none"}
    world : object, optional
        With ``moving_truth(t)``: needed for ``oracle``.
    tracker : mapping, optional
        The tracker's options.
    min_speed, horizon, max_growth, min_travel : float
        The tracked predictor's (:class:`~navlab.perception.prediction.TrackedPredictor`).
    noise_std : float
        The range noise, metres (the oracle's margin for a moving return).
    free_space_cue : bool, default True
        Let a track whose returns land where the known map has seen free space since
        the track's birth count as moving before it has travelled ``min_travel``: a
        person walking at the robot is found moving about a second sooner, and without
        it (their own body hides their birth place) only as they come near.
    stand_time : float, default 2.0
        Seconds. A track found moving that then stands this long (its speed below
        ``min_speed`` or not sure) is left to the known map again, and must show anew
        that it moves (see :class:`~navlab.perception.prediction.TrackedPredictor`).

    Examples
    --------
    >>> from navlab.core.grid import GridMap
    >>> from navlab.geometry.sweep import ray_disc_distance
    >>> g = GridMap.from_occupancy(np.zeros((40, 40), bool), resolution=0.1)
    >>> per = Perception(KnownMap(g))
    >>> angles = np.linspace(-np.pi, np.pi, 360, endpoint=False)
    >>> for k in range(20):
    ...     r = ray_disc_distance((2.0, 1.0), angles, [(1.0 + 0.05 * k, 2.5)], [0.3])
    ...     moving, changed = per.update(Scan((2.0, 1.0), 0.0, angles, r, 3.0), 0.1 * k)
    >>> len(moving), int(per.known.observed.sum())     # tracked, and no trail left
    (1, 0)
    """

    def __init__(self, known: KnownMap, *, prediction: str = "tracked", world: Any = None,
                 tracker: Mapping[str, Any] | None = None, min_speed: float = 0.1,
                 horizon: float = 3.0, max_growth: float = 0.3, min_travel: float = 0.5,
                 noise_std: float = 0.0, free_space_cue: bool = True,
                 stand_time: float = 2.0) -> None:
        if prediction not in PREDICTIONS:
            raise InvalidOption(f"prediction must be one of {', '.join(PREDICTIONS)}, "
                                f"got {prediction!r}")
        self.known = known
        self.prediction = prediction
        self.noise_std = float(noise_std)
        self.free_space_cue = bool(free_space_cue)
        self.tracker: Any = None
        self.predictor: Any = None
        if prediction == "tracked":
            from navlab.perception.tracking import Tracker

            self.tracker = Tracker(known.static, known.frame, **dict(tracker or {}))
            self.predictor = TrackedPredictor(self.tracker, horizon=horizon,
                                              min_speed=min_speed, max_growth=max_growth,
                                              min_travel=min_travel,
                                              stand_time=stand_time)
        elif prediction == "oracle":
            if world is None or not hasattr(world, "moving_truth"):
                raise InvalidOption("prediction 'oracle' needs a world with moving_truth(t)")
            self.predictor = OraclePredictor(world)
        self.moving = Moving.empty()
        self._cleared: set[int] = set()   # moving ids whose trail since birth was cleared
        self._since: dict[int, int] = {}  # track id: the known map's scans at its birth
        self._born_cells: dict[int, NDArray[np.int64]] = {}  # ... the cells it first marked

    def _moving_beams(self, scan: Scan, moving: Moving) -> NDArray[np.bool_] | None:
        """Which beams returned from a moving obstacle."""
        if not len(moving):
            return None
        if self.tracker is not None:
            return np.isin(self.tracker.beam_track, moving.ids)
        pts = np.full((len(scan.ranges), 2), np.inf)
        hit = scan.hits
        pts[hit] = scan.points()
        d = np.hypot(pts[:, None, 0] - moving.xy[None, :, 0],
                     pts[:, None, 1] - moving.xy[None, :, 1])
        tol = 2.0 * self.noise_std + 0.5 * self.known.frame.res
        return hit & (d <= moving.radius[None, :] + tol).any(axis=1)

    def _tell_predictor(self, scan: Scan) -> None:
        """Tell the predictor what the map has seen free since each track was born.

        Evidence counts only from the scans after a track's birth (or after it was last
        found standing, :meth:`TrackedPredictor.restarted`): an obstacle put down
        where the robot had seen free space (a wall drawn in the playground, a box
        dropped) stands on cells seen free *before* it came, and its visible face slides
        as the robot drives past, as a person would; but no beam crosses the cells
        under it afterwards. A person is told apart in either of two ways:

        * its birth place is seen free since: at least half of the cells its returns
          marked in its first scan (it walked on, across the robot's way or away from
          it). The cells, not the centre fitted to them: the centre of a thin wall's
          visible face lies beside the wall, in space the robot sees free when it drives
          round the wall's end;
        * with ``free_space_cue``, its returns land in cells seen free since its birth,
          at least half of them and two or more (in three scans: the predictor counts):
          it walked into space the robot's beams crossed in front of it, which is how a
          person walking straight at the robot, who hides their own birth place, is
          found moving.
        """
        known = self.known
        now = known.scans                    # this scan is not integrated yet
        tracks = self.tracker.tracks
        since = self._since
        alive = {tr.id for tr in tracks}
        born = self._born_cells
        for tr in tracks:
            since.setdefault(tr.id, now)
        for i in [i for i in since if i not in alive]:
            del since[i]
            born.pop(i, None)
        for i in self.predictor.restarted():
            since[i] = now
            born.pop(i, None)
        owner = np.asarray(self.tracker.beam_track)
        hit = known.hit_cells(scan)
        for i in np.unique(owner[owner > 0]).tolist():
            if i not in born:
                born[i] = hit[owner == i]
        confirmed = [tr for tr in tracks if tr.confirmed]
        if not owner.any() or not confirmed:
            self.predictor.left_its_origin([])
            return
        if self.free_space_cue:
            lit = owner > 0
            free = np.zeros(len(owner), dtype=bool)
            free[lit] = known.seen_free_since(hit[lit], [since[int(o)] for o in owner[lit]])
            uniq, total = np.unique(owner[lit], return_counts=True)
            in_free = np.array([int(np.count_nonzero(free[owner == u])) for u in uniq])
            entered = uniq[(in_free >= 2) & (2 * in_free >= total)]
            if len(entered):
                self.predictor.entered_free_space(entered.tolist())
        vacated = []
        for tr in confirmed:
            cells = born.get(tr.id)
            if cells is not None and len(cells):
                freed = int(known.seen_free_since(cells, since[tr.id]).sum())
                if 2 * freed >= len(cells):
                    vacated.append(tr.id)
        self.predictor.left_its_origin(vacated)

    def update(self, scan: Scan, t: float) -> tuple[Moving, NDArray[np.int64]]:
        """Take the scan taken at ``t``; returns the moving obstacles and the changed cells.

        The changed cells are the known map's, rows ``(x, y, blocked)``.
        """
        if self.tracker is not None:
            self.tracker.update(scan, t)
            self._tell_predictor(scan)
        moving = self.predictor.predict(t) if self.predictor is not None else Moving.empty(t)
        self.moving = moving
        skip = self._moving_beams(scan, moving)
        changed = self.known.integrate(scan, skip)
        if len(moving):
            xy, rad = [moving.xy], [moving.radius + 0.5 * self.known.frame.res]
            # a track just found moving: the cells it passed through since its birth
            # (marked while it was not known to move) are cleared too
            fresh = [k for k, i in enumerate(moving.ids.tolist()) if i not in self._cleared]
            if fresh and self.tracker is not None:
                origin = {tr.id: tr.origin for tr in self.tracker.tracks}
                for k in fresh:
                    i = int(moving.ids[k])
                    if i not in origin or not np.isfinite(origin[i]).all():
                        continue
                    a, b = np.asarray(origin[i], dtype=np.float64), moving.xy[k]
                    r = float(rad[0][k])
                    n = max(int(np.ceil(np.hypot(*(b - a)) / max(0.5 * r, 1e-3))), 1)
                    pts = a + (b - a) * (np.arange(n + 1) / n)[:, None]
                    xy.append(pts)
                    rad.append(np.full(n + 1, r))
            self._cleared = set(moving.ids.tolist())
            cleared = self.known.clear_discs(np.concatenate(xy), np.concatenate(rad))
            if len(cleared):
                changed = _merge(changed, cleared)
        return moving, changed


def _merge(a: NDArray[np.int64], b: NDArray[np.int64]) -> NDArray[np.int64]:
    """The changes of an update ``a`` then a clearing ``b``, as one update's.

    ``b`` only clears cells that were blocked after ``a``: one that ``a`` had just
    blocked is back as it was (no change); any other is a change of its own.
    """
    marked = {(x, y) for x, y, s in a.tolist() if s == 1}
    undone = {(x, y) for x, y, _ in b.tolist()} & marked
    keep_a = [r for r in a.tolist() if (r[0], r[1]) not in undone]
    keep_b = [r for r in b.tolist() if (r[0], r[1]) not in undone]
    return np.array(keep_a + keep_b, dtype=np.int64).reshape(-1, 3)
