r"""From path to trajectory: a time parameterisation under a robot's limits.

A path says *where* the robot goes; a trajectory also says *when*.
:func:`time_parameterize` gives every pose of a path a time, a signed speed and a turn
rate, as fast as the robot's :class:`Limits` allow:

* ``|v| <= v_max``, ``|dv/dt| <= a_max`` (speeding up and slowing down alike);
* ``|omega| = |v| * |kappa| <= omega_max`` (a turn-rate bound, a differential drive);
* ``v^2 * |kappa| <= a_lat_max`` (a lateral-acceleration bound, a car);
* ``v = 0`` at a cusp (the robot stops, then drives the other way) and on both sides of
  a turn on the spot (which then takes ``|dtheta| / omega_max``).

The path is first resampled so that consecutive samples are at most ``max_step`` apart
(new samples on the straight segments between the given poses; theta interpolated the
short way round). Each sample ``i`` gets a curvature ``kappa_i`` and so a speed cap
``min(v_max, omega_max / |kappa_i|, sqrt(a_lat_max / |kappa_i|))``; the classic two
passes then give the fastest speeds under the caps and the acceleration bound:

    forward   ``v[i+1] = min(cap[i+1], sqrt(v[i]^2 + 2 a_max ds_i))``, from ``v_start``
    backward  ``v[i] = min(v[i], sqrt(v[i+1]^2 + 2 a_max ds_i))``, from ``v_end``

Between samples the acceleration is constant (``v^2`` is linear in arc length), so a
step of length ``ds_i`` takes ``ds_i / ((v_i + v_{i+1}) / 2)``. The profile is exact
at the samples on a straight line (the trapezoid, or the triangle of a short one); a
switch from speeding up to cruising inside a step costs a time of order ``ds^2``.

Poses and curvature
-------------------
``(n, 3)`` poses ``(x, y, theta)``
    theta is the robot's heading as given. Curvature is ``dtheta / ds``: per step
    ``|dtheta_i| / ds_i`` and per sample the central difference over both neighbouring
    steps (angles wrapped). Without ``directions`` a step is driven in reverse when it
    moves against the heading: ``cos`` of the angle between the motion and the mean
    heading of its two poses (the chord direction of an arc) below 0.
``(n, 2)`` points ``(x, y)``
    theta is the direction of travel: that of the segment leaving each point (a
    repeated point takes that of the next move, the last point the one it arrives
    with), turned by ``pi`` where the robot reverses. Curvature at a vertex of the
    resampled path is its turning angle over the mean length of its two segments, so
    a sharp corner of a grid path gets a large curvature and a low speed: the heading
    turns within the one sampled step before the corner (at most ``max_step`` long).
    The corner's speed therefore falls with ``max_step``, and as ``max_step`` shrinks
    the trajectory tends to the exact polyline's: stop at each corner and turn on the
    spot (``|turn| / omega_max``). A polyline that stands for a *smooth* curve (the
    output of :func:`~navlab.path.smooth`, say) is read the same way, corner by corner:
    give ``max_step`` at least its spacing, or give poses with the headings, for the
    curve's own curvature. With ``omega_max`` and ``a_lat_max`` both infinite no corner
    slows the robot.

Every sample's cap uses the largest of its own curvature and those of the steps on
either side, so the turn rate and the lateral acceleration hold over each whole step.

``directions[i]`` is the direction (``+1`` forward, ``-1`` reverse) in which the robot
drives *into* pose ``i``; the step from ``i`` to ``i + 1`` is driven in direction
``directions[i + 1]``, so pose ``i`` is a cusp when ``directions[i] !=
directions[i + 1]`` (``directions[0]`` differing from ``directions[1]`` makes the first
pose a cusp, which needs ``v_start = 0``). The output speed ``v`` is signed with it.

Units are those of the path (metres or cells) and seconds; angles are radians, and the
trajectory's theta lies in ``[-pi, pi)``. Angular acceleration is not bounded.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from navlab.core.errors import InvalidOption, MapFormatError

__all__ = ["Limits", "Trajectory", "time_parameterize"]

_TAU = 2.0 * math.pi
#: Relative slack of the checks that ``v_start`` / ``v_end`` can be kept.
_SLACK = 1e-12
#: The default ``max_step`` never goes below ``length / _MAX_EXTRA`` samples' worth.
_MAX_EXTRA = 100_000

CSV_HEADER = "t,x,y,theta,v,omega"


def _wrap(a: NDArray[np.float64]) -> NDArray[np.float64]:
    """Angles in ``[-pi, pi)``."""
    return np.mod(a + math.pi, _TAU) - math.pi


def _wrap_angle(a: float) -> float:
    """One angle in ``[-pi, pi)``."""
    return (a + math.pi) % _TAU - math.pi


def _number(value: object, name: str) -> float:
    """``value`` as a float (not NaN), or an :class:`InvalidOption` naming ``name``."""
    if isinstance(value, bool):
        raise InvalidOption(f"{name} must be a number; got {value!r}")
    try:
        v = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise InvalidOption(f"{name} must be a number; got {value!r}") from None
    if math.isnan(v):
        raise InvalidOption(f"{name} must be a number; got {value!r}")
    return v


@dataclass(frozen=True)
class Limits:
    """What the robot can do, in path units (metres or cells) and seconds.

    Attributes
    ----------
    v_max : float
        Linear speed bound, finite and ``> 0``.
    a_max : float
        Linear acceleration (and deceleration) bound, finite and ``> 0``.
    omega_max : float, default inf
        Turn-rate bound (rad/s), ``> 0``: ``|v| <= omega_max / |kappa|``. It must be
        finite for a path that turns on the spot.
    a_lat_max : float, default inf
        Lateral-acceleration bound, ``> 0``: ``v^2 <= a_lat_max / |kappa|`` (a car).
    v_start, v_end : float, default 0
        Speed at the first and the last pose, in ``[0, v_max]``. A path that cannot
        keep them (too sharp a first pose, too short to brake or to speed up) is an
        error, not a silently different speed.

    Raises
    ------
    InvalidOption
        A field out of range, naming it (``limits.a_max must be ...; got -1.0``).

    Examples
    --------
    >>> Limits(v_max=1.0, a_max=0.5, omega_max=2.0)
    Limits(v_max=1.0, a_max=0.5, omega_max=2.0, a_lat_max=inf, v_start=0.0, v_end=0.0)
    >>> Limits(v_max=1.0, a_max=-1.0)
    Traceback (most recent call last):
    ...
    navlab.core.errors.InvalidOption: limits.a_max must be a finite number > 0; got -1.0
    """

    v_max: float
    a_max: float
    omega_max: float = math.inf
    a_lat_max: float = math.inf
    v_start: float = 0.0
    v_end: float = 0.0

    def __post_init__(self) -> None:
        for name, finite in (("v_max", True), ("a_max", True),
                             ("omega_max", False), ("a_lat_max", False)):
            raw = getattr(self, name)
            value = _number(raw, f"limits.{name}")
            if not (value > 0 and (math.isfinite(value) or not finite)):
                need = "a finite number > 0" if finite else "> 0 (math.inf for no bound)"
                raise InvalidOption(f"limits.{name} must be {need}; got {raw!r}")
            object.__setattr__(self, name, value)
        for name in ("v_start", "v_end"):
            raw = getattr(self, name)
            value = _number(raw, f"limits.{name}")
            if not 0.0 <= value <= self.v_max:
                raise InvalidOption(
                    f"limits.{name} must be in [0, v_max = {self.v_max:g}]; got {raw!r}"
                )
            object.__setattr__(self, name, value)


@dataclass(frozen=True, eq=False)
class Trajectory:
    """A path in time: one row per sample (the arrays are read-only).

    Attributes
    ----------
    t : ndarray, shape (n,)
        Seconds; ``t[0] = 0``, non-decreasing (a repeated pose takes no time).
    x, y, theta : ndarray, shape (n,)
        Poses; theta in radians, in ``[-pi, pi)``.
    v : ndarray, shape (n,)
        Signed speed: negative while reversing, 0 at a cusp and at a turn on the spot.
    omega : ndarray, shape (n,)
        Turn rate (rad/s): ``omega[i]`` is the mean over the step from sample ``i`` to
        ``i + 1`` (its ``dtheta / dt``); the last sample repeats the last step's.
    s : ndarray, shape (n,)
        Arc length driven so far (unsigned, cumulative).
    """

    t: NDArray[np.float64]
    x: NDArray[np.float64]
    y: NDArray[np.float64]
    theta: NDArray[np.float64]
    v: NDArray[np.float64]
    omega: NDArray[np.float64]
    s: NDArray[np.float64]

    def __len__(self) -> int:
        return len(self.t)

    @property
    def duration_s(self) -> float:
        """The time the whole path takes, ``t[-1]`` (seconds)."""
        return float(self.t[-1])

    def at(self, time: float) -> tuple[float, float, float, float, float]:
        """``(x, y, theta, v, omega)`` at ``time`` seconds, clamped to ``[0, duration_s]``.

        Inside a step the acceleration is constant: the speed is linear in time and
        the arc length quadratic; the pose is the path's at that arc length (theta
        turned the short way round; linear in time on a turn on the spot), and omega is
        the step's.

        Examples
        --------
        >>> tr = time_parameterize([(0, 0), (4, 0)], Limits(v_max=1.0, a_max=1.0))
        >>> [round(c, 9) for c in tr.at(tr.duration_s / 2)]      # half way, cruising
        [2.0, 0.0, 0.0, 1.0, 0.0]
        >>> tr.at(-1.0) == tr.at(0.0), tr.at(99.0)[:2]
        (True, (4.0, 0.0))
        """
        tt = _number(time, "time")
        n = len(self.t)
        tt = min(max(tt, 0.0), self.duration_s)
        i = int(np.searchsorted(self.t, tt, side="right")) - 1
        if i >= n - 1:
            return self._sample(n - 1)
        i = max(i, 0)
        t0, t1 = float(self.t[i]), float(self.t[i + 1])
        dt = t1 - t0                       # > 0: t[i] <= tt < t[i + 1]
        tau = tt - t0
        a0, a1 = abs(float(self.v[i])), abs(float(self.v[i + 1]))
        ds = float(self.s[i + 1] - self.s[i])
        speed = a0 + (a1 - a0) * tau / dt
        if ds > 0:
            f = min(max((a0 * tau + 0.5 * (a1 - a0) * tau * tau / dt) / ds, 0.0), 1.0)
        else:
            f = tau / dt
        sign = -1.0 if (self.v[i + 1] < 0 or (self.v[i + 1] == 0 and self.v[i] < 0)) else 1.0
        th0 = float(self.theta[i])
        dth = _wrap_angle(float(self.theta[i + 1]) - th0)
        theta = _wrap_angle(th0 + f * dth)
        x = float(self.x[i] + f * (self.x[i + 1] - self.x[i]))
        y = float(self.y[i] + f * (self.y[i + 1] - self.y[i]))
        return x, y, theta, sign * speed, float(self.omega[i])

    def _sample(self, i: int) -> tuple[float, float, float, float, float]:
        return (float(self.x[i]), float(self.y[i]), float(self.theta[i]),
                float(self.v[i]), float(self.omega[i]))

    def rows(self) -> NDArray[np.float64]:
        """The samples as an ``(n, 6)`` array: columns ``t, x, y, theta, v, omega``.

        Examples
        --------
        >>> tr = time_parameterize([(0, 0)], Limits(v_max=1.0, a_max=1.0))
        >>> tr.rows().tolist()
        [[0.0, 0.0, 0.0, 0.0, 0.0, 0.0]]
        """
        return np.column_stack((self.t, self.x, self.y, self.theta, self.v, self.omega))

    def to_csv(self, path: str | os.PathLike[str]) -> None:
        """Write the rows to a CSV file with a ``t,x,y,theta,v,omega`` header.

        Numbers are written in full (they read back to the same floats). The file is
        written atomically: a temporary file beside it, then a rename, so a failure
        leaves no half-written file (and an old file as it was).

        Raises
        ------
        InvalidOption
            The file cannot be written (its directory does not exist, ...), naming it.

        Examples
        --------
        >>> import tempfile, pathlib
        >>> tr = time_parameterize([(0, 0), (1, 0)], Limits(v_max=1.0, a_max=1.0))
        >>> with tempfile.TemporaryDirectory() as d:
        ...     tr.to_csv(pathlib.Path(d) / "traj.csv")
        ...     lines = (pathlib.Path(d) / "traj.csv").read_text().splitlines()
        >>> lines[0], len(lines) == len(tr) + 1
        ('t,x,y,theta,v,omega', True)
        """
        from navlab.io._common import atomic_write

        lines = [CSV_HEADER]
        lines += [",".join(repr(c) for c in row) for row in self.rows().tolist()]
        try:
            atomic_write({path: ("\n".join(lines) + "\n").encode()})
        except MapFormatError as exc:
            raise InvalidOption(str(exc)) from None


def _poses(points: ArrayLike) -> NDArray[np.float64]:
    try:
        q = np.array(points, dtype=np.float64)
    except (TypeError, ValueError):
        raise InvalidOption(
            f"points must be numbers, shape (n, 2) or (n, 3); got {points!r:.80}"
        ) from None
    if q.ndim != 2 or q.shape[1] not in (2, 3):
        raise InvalidOption(
            f"points must have shape (n, 2) positions or (n, 3) poses; got shape {q.shape}"
        )
    if len(q) < 1:
        raise InvalidOption("points must hold at least one pose; got 0")
    bad = np.flatnonzero(~np.all(np.isfinite(q), axis=1))
    if bad.size:
        i = int(bad[0])
        raise InvalidOption(f"points[{i}] must be finite numbers; got {q[i].tolist()}")
    return q


def _directions(directions: ArrayLike, n: int) -> NDArray[np.float64]:
    try:
        d = np.array(directions, dtype=np.float64)
    except (TypeError, ValueError):
        raise InvalidOption(f"directions must be +1 or -1 per pose; got {directions!r:.80}") \
            from None
    if d.ndim != 1 or len(d) != n:
        raise InvalidOption(
            f"directions must have one entry per pose ({n}); got shape {d.shape}"
        )
    bad = np.flatnonzero((d != 1) & (d != -1))
    if bad.size:
        i = int(bad[0])
        raise InvalidOption(f"directions[{i}] must be +1 or -1; got {d[i]!r}")
    return d


def _fill(values: NDArray[np.float64], known: NDArray[np.bool_]) -> NDArray[np.float64]:
    """``values`` where ``known``, else the last known before it.

    A leading unknown run takes the first known value; nothing known gives all ``+1``.
    """
    if not known.any():
        return np.ones_like(values)
    idx = np.where(known, np.arange(len(values)), -1)
    idx = np.maximum.accumulate(idx)
    idx[idx < 0] = int(np.flatnonzero(known)[0])
    return values[idx]


def _default_step(limits: Limits, length: float) -> float:
    step = min(0.05 * limits.v_max ** 2 / limits.a_max, length / 200.0)
    return max(step, length / _MAX_EXTRA)


def time_parameterize(
    points: ArrayLike,
    limits: Limits,
    *,
    directions: ArrayLike | None = None,
    max_step: float | None = None,
) -> Trajectory:
    """The fastest trajectory along a path under speed, acceleration and turn limits.

    Parameters
    ----------
    points : array_like, shape (n, 2) or (n, 3)
        Positions ``(x, y)`` of a grid, any-angle or sampling path (theta is then the
        direction of travel), or poses ``(x, y, theta)`` of a planner that gives the
        heading. Repeated points are allowed (they take no time); for ``(n, 3)`` a
        repeated position with a new heading is a turn on the spot.
    limits : Limits
        The robot's bounds and the speeds at both ends.
    directions : array_like of {+1, -1}, shape (n,), optional
        The direction in which the robot drives into each pose (the step from ``i`` to
        ``i + 1`` goes in ``directions[i + 1]``). Default: for ``(n, 3)`` poses, inferred
        from the headings (reverse where a step moves against them); for ``(n, 2)``
        all forward.
    max_step : float, optional
        Resample so that consecutive samples are at most this far apart (path units).
        Default ``min(0.05 * v_max**2 / a_max, length / 200)`` (at least ten samples
        while speeding up to ``v_max``, at least 200 along the path), but not below
        ``length / 100_000``.

    Returns
    -------
    Trajectory
        One sample per pose of the resampled path; a single pose (or a path that never
        moves) gives a trajectory of duration 0 unless it turns on the spot.

    Raises
    ------
    InvalidOption
        A malformed input (naming the field and the value), a turn on the spot with an
        infinite ``limits.omega_max``, or a ``v_start`` / ``v_end`` the path cannot keep.

    Examples
    --------
    A straight line of 4 at ``v_max = 1``, ``a_max = 1``: one second to speed up, two at
    full speed, one to stop (the trapezoid, ``L / v_max + v_max / a_max``):

    >>> lim = Limits(v_max=1.0, a_max=1.0)
    >>> round(time_parameterize([(0, 0), (4, 0)], lim).duration_s, 9)
    5.0

    Forward to ``x = 2``, then back to ``x = 1`` with the same heading (inferred as
    reverse): a stop at the cusp, and the sum of the two trapezoids (3 s + 2 s, here to
    2e-5 s: the switches to cruising fall inside sampled steps):

    >>> tr = time_parameterize([(0, 0, 0), (2, 0, 0), (1, 0, 0)], lim)
    >>> round(tr.duration_s, 3), float(tr.v[np.argmax(tr.x)]), float(tr.v.min()) < 0
    (5.0, 0.0, True)

    A diff-drive turning on the spot takes ``|dtheta| / omega_max``:

    >>> turn = Limits(v_max=1.0, a_max=1.0, omega_max=0.5)
    >>> time_parameterize([(0, 0, 0), (0, 0, np.pi / 2)], turn).duration_s
    3.141592653589793
    """
    if not isinstance(limits, Limits):
        raise InvalidOption(f"limits must be a navlab.path.Limits; got {limits!r:.80}")
    q = _poses(points)
    n = len(q)
    has_theta = q.shape[1] == 3
    xy = q[:, :2]
    step = np.diff(xy, axis=0)
    seg_len = np.hypot(step[:, 0], step[:, 1])
    moving = seg_len > 0

    # Direction of each step (n - 1) and of each pose (the step driven into it).
    if directions is not None:
        d = _directions(directions, n)
        sdir = d[1:]
    elif has_theta and n > 1:
        th_in = q[:, 2]
        mid = th_in[:-1] + 0.5 * _wrap(np.diff(th_in))
        along = np.cos(mid) * step[:, 0] + np.sin(mid) * step[:, 1]
        sdir = _fill(np.where(along < 0, -1.0, 1.0), moving)
        d = np.concatenate([sdir[:1], sdir])
    else:
        sdir = np.ones(n - 1)
        d = np.ones(n)
    cusp = np.zeros(n, dtype=bool)
    cusp[:-1] = d[:-1] != d[1:]

    # Headings: given, or the direction of travel (the next move's), turned when reversing.
    if has_theta:
        th = q[:, 2].copy()
        travel = th
    elif n > 1 and moving.any():
        src = np.searchsorted(np.flatnonzero(moving), np.arange(n), side="left")
        src = np.flatnonzero(moving)[np.minimum(src, int(moving.sum()) - 1)]
        travel = np.arctan2(step[src, 1], step[src, 0])
        th = travel + np.where(sdir[src] < 0, math.pi, 0.0)
    else:
        travel = th = np.zeros(n)
    dth = _wrap(np.diff(th))
    inplace = ~moving & (dth != 0)
    if inplace.any() and not math.isfinite(limits.omega_max):
        i = int(np.flatnonzero(inplace)[0])
        raise InvalidOption(
            f"limits.omega_max must be finite: the path turns on the spot at pose {i} "
            f"(by {math.degrees(abs(float(dth[i]))):.6g} degrees); got inf"
        )

    # Poses where the speed is 0: cusps, both ends of a turn on the spot, and the ends
    # at v_start / v_end = 0 (those, spread over repeated points, for the midpoint rule).
    pinned = cusp.copy()
    pinned[:-1] |= inplace
    pinned[1:] |= inplace
    zero = pinned.copy()
    zero[0] |= limits.v_start == 0
    zero[-1] |= limits.v_end == 0
    group = np.concatenate([[0], np.cumsum(moving)])
    zero = (np.bincount(group, weights=zero.astype(np.float64)) > 0)[group]

    # Resample: k sub-steps per segment (a moving segment between two stops gets at
    # least two, so its middle sample can move).
    length = float(seg_len.sum())
    if max_step is None:
        h = _default_step(limits, length) if length > 0 else 1.0
    else:
        h = _number(max_step, "max_step")
        if not (h > 0 and math.isfinite(h)):
            raise InvalidOption(f"max_step must be a finite number > 0; got {max_step!r}")
    k = np.where(moving, np.maximum(np.ceil(seg_len / h - 1e-9), 1), 1).astype(np.int64)
    k = np.where(moving & zero[:-1] & zero[1:], np.maximum(k, 2), k)
    m = 1 + int(k.sum())
    seg = np.repeat(np.arange(n - 1), k)
    first = np.repeat(np.cumsum(k) - k, k)
    j = np.arange(m - 1) - first + 1
    f = j / np.repeat(k, k).astype(np.float64)
    end = j == k[seg]
    ox = np.empty(m)
    oy = np.empty(m)
    oth = np.empty(m)
    otr = np.empty(m)
    ox[0], oy[0], oth[0], otr[0] = xy[0, 0], xy[0, 1], th[0], travel[0]
    ox[1:] = np.where(end, xy[seg + 1, 0], xy[seg, 0] + f * step[seg, 0])
    oy[1:] = np.where(end, xy[seg + 1, 1], xy[seg, 1] + f * step[seg, 1])
    if has_theta:
        oth[1:] = np.where(end, th[seg + 1], th[seg] + f * dth[seg])
        otr = oth
    else:
        oth[1:] = np.where(end, th[seg + 1], th[seg])
        otr[1:] = np.where(end, travel[seg + 1], travel[seg])
    pos = np.concatenate([[0], np.cumsum(k)])
    stop = np.zeros(m, dtype=bool)
    stop[pos[pinned]] = True
    sign = np.ones(m)
    if m > 1:
        sign[1:] = sdir[seg]
        sign[0] = sdir[0]

    # Curvature per sub-step and per sample; the cap per sample.
    ds = np.hypot(np.diff(ox), np.diff(oy))
    dtheta = _wrap(np.diff(oth))
    kappa = _curvature(ds, dtheta, None if has_theta else otr)
    with np.errstate(divide="ignore"):
        cap = np.minimum(limits.v_max, np.minimum(limits.omega_max / kappa,
                                                  np.sqrt(limits.a_lat_max / kappa)))
    cap[stop] = 0.0

    speed = _passes(cap, ds, limits, stop)

    with np.errstate(divide="ignore", invalid="ignore"):
        vsum = speed[:-1] + speed[1:]
        dt = np.where(ds > 0, 2.0 * ds / np.where(vsum > 0, vsum, 0.0),
                      np.abs(dtheta) / limits.omega_max)
    if not np.all(np.isfinite(dt)):  # pragma: no cover - a step so short it underflows
        i = int(np.flatnonzero(~np.isfinite(dt))[0])
        raise InvalidOption(f"points: the path turns too sharply to drive near sample {i}")
    t = np.concatenate([[0.0], np.cumsum(dt)])
    with np.errstate(divide="ignore", invalid="ignore"):
        om_step = np.where(dt > 0, dtheta / np.where(dt > 0, dt, 1.0), 0.0)
    omega = np.concatenate([om_step, om_step[-1:]]) if m > 1 else np.zeros(1)
    arrays = (t, ox, oy, _wrap(oth), sign * speed, omega,
              np.concatenate([[0.0], np.cumsum(ds)]))
    for a in arrays:
        a.setflags(write=False)
    return Trajectory(*arrays)


def _curvature(ds: NDArray[np.float64], dtheta: NDArray[np.float64],
               travel: NDArray[np.float64] | None) -> NDArray[np.float64]:
    """``|kappa|`` per sample: the largest of its own and its two steps' ``|dtheta| / ds``.

    Its own: the central difference ``(dtheta_{i-1} + dtheta_i) / (ds_{i-1} + ds_i)``
    for poses (``travel`` None), else the turning angle of the direction of ``travel``
    over the mean length of the moving steps before and after (repeated points skipped).
    """
    m = len(ds) + 1
    kappa = np.zeros(m)
    if m < 2:
        return kappa
    moving = ds > 0
    safe = np.where(moving, ds, 1.0)
    k_step = np.where(moving, np.abs(dtheta) / safe, 0.0)
    if m > 2:
        if travel is None:
            num = np.abs(dtheta[:-1] + dtheta[1:])
            den = ds[:-1] + ds[1:]
        else:
            num = np.abs(_wrap(travel[1:-1] - travel[:-2]))
            steps = np.arange(m - 1)
            before = np.maximum.accumulate(np.where(moving, steps, -1))[:-1]
            after = np.minimum.accumulate(np.where(moving, steps, m)[::-1])[::-1][1:]
            ok = (before >= 0) & (after < m - 1)
            den = np.where(ok, 0.5 * (ds[np.maximum(before, 0)] + ds[np.minimum(after, m - 2)]),
                           0.0)
        kappa[1:-1] = np.where(den > 0, num / np.where(den > 0, den, 1.0), 0.0)
    kappa[:-1] = np.maximum(kappa[:-1], k_step)
    kappa[1:] = np.maximum(kappa[1:], k_step)
    return kappa


def _passes(cap: NDArray[np.float64], ds: NDArray[np.float64], limits: Limits,
            stop: NDArray[np.bool_]) -> NDArray[np.float64]:
    """The forward and backward passes; checks that ``v_start`` and ``v_end`` hold."""
    c = cap.tolist()
    step = ds.tolist()
    m = len(c)
    two_a = 2.0 * limits.a_max
    v0, v1 = limits.v_start, limits.v_end
    for end, value, what in ((0, v0, "first"), (m - 1, v1, "last")):
        name = "v_start" if end == 0 else "v_end"
        if value > c[end] * (1 + _SLACK):
            if stop[end]:
                raise InvalidOption(
                    f"limits.{name} must be 0: the path reverses or turns on the spot at "
                    f"its {what} pose; got {value!r}"
                )
            raise InvalidOption(
                f"limits.{name} must be at most {c[end]:.6g}, the curvature limit at the "
                f"path's {what} pose; got {value!r}"
            )
    v = [0.0] * m
    v[0] = min(v0, c[0])
    sqrt = math.sqrt
    for i in range(m - 1):
        v[i + 1] = min(c[i + 1], sqrt(v[i] * v[i] + two_a * step[i]))
    if v1 > v[-1] * (1 + _SLACK):
        raise InvalidOption(
            f"limits.v_end must be at most {v[-1]:.6g}: the path is too short or too "
            f"sharp to reach more at its last pose; got {v1!r}"
        )
    v[-1] = min(v[-1], v1)
    for i in range(m - 2, -1, -1):
        v[i] = min(v[i], sqrt(v[i + 1] * v[i + 1] + two_a * step[i]))
    if v0 > v[0] * (1 + _SLACK):
        raise InvalidOption(
            f"limits.v_start must be at most {v[0]:.6g}: the path is too short or too "
            f"sharp to brake from more; got {v0!r}"
        )
    out = np.array(v, dtype=np.float64)
    out[stop] = 0.0
    return out
