r"""Robot footprints (disc, rectangle, polygon) and their exact test against grid squares.

A footprint is the robot's shape in its own frame: ``x`` forward, ``y`` to the left,
the origin at the *pose point* (the point that the planner moves: the rear axle of a
car, the centre of a round robot). Units are those of the poses it is used with:
cells for the planners, metres for the simulator (scale with :meth:`Footprint.scaled`).

**The test.** A pose ``(x, y, theta)`` collides when the footprint placed there
*touches* a blocked cell's closed square (cell ``(i, j)`` is ``[i - 0.5, i + 0.5] x
[j - 0.5, j + 0.5]``) or reaches off the map: the same rule as today's inflation
(:func:`navlab.cspace.inflate` blocks a cell where the disc around its centre
touches an obstacle), so a disc footprint gives the same answers as the radius.
``closed=False`` asks for overlap of positive area instead (touching is not a
collision, as in :mod:`navlab.geometry.sweep`). The test is exact up to floating
point: polygon edges are clipped against each square (Liang-Barsky), a square inside
the polygon is found by a crossing-number test of its centre, distances between
convex pieces are attained at a vertex of one of them.

**Poses** are ``(x, y, theta)`` in continuous cell coordinates: ``x`` along the
columns, ``y`` down the rows, ``theta`` counter-clockwise *as the map is drawn* (0
faces the last column, pi/2 the first row), so a footprint keeps its left on its left
in the pictures.

**Along a motion.** Sample the motion so that no point of the footprint moves more
than ``step`` between two samples (``|ds| + rho |dtheta| <= step``, ``rho`` the
circumscribed radius, :func:`motion_step`) and test each sample with the footprint
grown by ``pad = step / 2``: every point of the swept region is within ``step / 2``
of the footprint at one of the two samples it lies between, so a motion passed free
never touches an obstacle.

**Speed.** Each pose first reads the map's clearance (distance from a cell centre to
the nearest obstacle square, :func:`navlab.cspace.clearance_cells` with the edge as a
wall): when it exceeds the circumscribed radius plus the pad plus the pose's offset
from its cell centre, the pose is free without looking at a square. Only poses near
obstacles test squares, and only the blocked ones in the footprint's bounding box.

Examples
--------
>>> fp = Footprint.parse("rect:4,2,1")          # 4 x 2, centre 1 ahead of the pose point
>>> fp.kind, fp.vertices.tolist()
('rect', [[3.0, -1.0], [3.0, 1.0], [-1.0, 1.0], [-1.0, -1.0]])
>>> round(fp.circumscribed_radius, 4), fp.inscribed_radius
(3.1623, 1.0)
>>> Footprint.parse("rect:0,1")
Traceback (most recent call last):
...
navlab.core.errors.InvalidOption: footprint 'rect:0,1': LENGTH and WIDTH must be > 0; got 0, 1
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from navlab.core.errors import InvalidOption
from navlab.core.jit import njit

__all__ = ["FOOTPRINT_SYNTAX", "Footprint", "footprint_kernel", "motion_step", "poses_collide"]

#: the footprint syntax of the command line and the scenario files
FOOTPRINT_SYNTAX = "disc:R | rect:LENGTH,WIDTH[,X_OFFSET] | polygon:X1,Y1;X2,Y2;..."


def _numbers(text: str, spec: str, what: str) -> list[float]:
    try:
        values = [float(v) for v in text.split(",")]
    except ValueError:
        raise InvalidOption(f"footprint {spec!r}: {what} must be numbers; got {text!r}") from None
    if not all(math.isfinite(v) for v in values):
        raise InvalidOption(f"footprint {spec!r}: {what} must be finite; got {text!r}")
    return values


def _segments_cross(p: NDArray[np.float64], q: NDArray[np.float64],
                    r: NDArray[np.float64], s: NDArray[np.float64]) -> bool:
    """Whether segments pq and rs share a point (collinear overlaps included)."""
    def orient(a: NDArray[np.float64], b: NDArray[np.float64], c: NDArray[np.float64]) -> float:
        return float((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]))

    def on(a: NDArray[np.float64], b: NDArray[np.float64], c: NDArray[np.float64]) -> bool:
        return bool(min(a[0], b[0]) <= c[0] <= max(a[0], b[0])
                    and min(a[1], b[1]) <= c[1] <= max(a[1], b[1]))

    d1, d2, d3, d4 = orient(r, s, p), orient(r, s, q), orient(p, q, r), orient(p, q, s)
    if ((d1 > 0) != (d2 > 0)) and ((d3 > 0) != (d4 > 0)) and d1 and d2 and d3 and d4:
        return True
    return ((d1 == 0 and on(r, s, p)) or (d2 == 0 and on(r, s, q))
            or (d3 == 0 and on(p, q, r)) or (d4 == 0 and on(p, q, s)))


@dataclass(frozen=True, eq=False)
class Footprint:
    """A robot's shape in its frame (``x`` forward, ``y`` left), about its pose point.

    Build one with :meth:`disc`, :meth:`rect`, :meth:`polygon` or :meth:`parse`.

    Attributes
    ----------
    kind : str
        ``"disc"``, ``"rect"`` or ``"polygon"``.
    radius : float
        The disc's radius (0 for a point); 0 for the polygons.
    vertices : ndarray, shape (m, 2)
        The polygon counter-clockwise (empty for a disc).
    """

    kind: str
    radius: float
    vertices: NDArray[np.float64]

    @classmethod
    def disc(cls, radius: float) -> Footprint:
        """A round robot of ``radius`` (0: a point) centred on its pose point."""
        r = float(radius)
        if not math.isfinite(r) or r < 0:
            raise InvalidOption(f"footprint disc radius must be a number >= 0; got {radius}")
        v = np.zeros((0, 2))
        v.setflags(write=False)
        return cls("disc", r, v)

    @classmethod
    def rect(cls, length: float, width: float, x_offset: float = 0.0) -> Footprint:
        """A ``length`` x ``width`` rectangle whose centre lies ``x_offset`` ahead."""
        ln, wd, off = float(length), float(width), float(x_offset)
        if not (math.isfinite(ln) and math.isfinite(wd) and math.isfinite(off)):
            raise InvalidOption(f"footprint rect must be finite; got {length}, {width}, {x_offset}")
        if ln <= 0 or wd <= 0:
            raise InvalidOption(f"footprint rect LENGTH and WIDTH must be > 0; got {length:g}, "
                                f"{width:g}")
        a, b = ln / 2.0, wd / 2.0
        v = np.array([[off + a, -b], [off + a, b], [off - a, b], [off - a, -b]])
        v.setflags(write=False)
        return cls("rect", 0.0, v)

    @classmethod
    def polygon(cls, points: ArrayLike) -> Footprint:
        """A simple polygon (at least three corners, any orientation, not self-crossing)."""
        try:
            v = np.array(points, dtype=np.float64)
        except (TypeError, ValueError):
            raise InvalidOption("footprint polygon must be a list of (x, y) corners") from None
        if v.ndim != 2 or v.shape[1] != 2 or len(v) < 3:
            raise InvalidOption(f"footprint polygon needs at least 3 (x, y) corners; got "
                                f"shape {v.shape}")
        if not np.all(np.isfinite(v)):
            raise InvalidOption("footprint polygon has a corner that is not a finite number")
        m = len(v)
        for i in range(m):
            for j in range(i + 1, m):
                if j == i + 1 or (i == 0 and j == m - 1):
                    continue  # neighbours share a corner
                if _segments_cross(v[i], v[(i + 1) % m], v[j], v[(j + 1) % m]):
                    raise InvalidOption(f"footprint polygon crosses itself (edges {i + 1} and "
                                        f"{j + 1})")
        x, y = v[:, 0], v[:, 1]
        area2 = float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))
        if abs(area2) < 1e-12:
            raise InvalidOption("footprint polygon has no area (its corners are on one line)")
        if area2 < 0:
            v = v[::-1].copy()
        v.setflags(write=False)
        return cls("polygon", 0.0, v)

    @classmethod
    def parse(cls, spec: str | Footprint) -> Footprint:
        """A footprint from its text.

        ``disc:R``, ``rect:LENGTH,WIDTH[,X_OFFSET]`` or ``polygon:X1,Y1;X2,Y2;...``.

        Examples
        --------
        >>> Footprint.parse("disc:0.3").radius
        0.3
        >>> Footprint.parse("polygon:0,0;1,0;0,1").vertices.tolist()
        [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]
        >>> Footprint.parse("square:1")
        Traceback (most recent call last):
        ...
        navlab.core.errors.InvalidOption: footprint 'square:1': unknown kind 'square'; ...
        """
        if isinstance(spec, Footprint):
            return spec
        if not isinstance(spec, str) or ":" not in spec:
            raise InvalidOption(f"footprint {spec!r} must be written {FOOTPRINT_SYNTAX}")
        kind, _, body = spec.partition(":")
        kind = kind.strip().lower()
        try:
            if kind == "disc":
                values = _numbers(body, spec, "R")
                if len(values) != 1:
                    raise InvalidOption(f"footprint {spec!r}: disc takes one radius, disc:R")
                return cls.disc(values[0])
            if kind == "rect":
                values = _numbers(body, spec, "LENGTH,WIDTH[,X_OFFSET]")
                if len(values) not in (2, 3):
                    raise InvalidOption(f"footprint {spec!r}: rect takes LENGTH,WIDTH[,X_OFFSET]")
                return cls.rect(*values)
            if kind == "polygon":
                corners = [_numbers(c, spec, "each corner X,Y")
                           for c in body.split(";") if c.strip()]
                if any(len(c) != 2 for c in corners):
                    raise InvalidOption(f"footprint {spec!r}: each corner is X,Y, corners "
                                        "separated by ';'")
                return cls.polygon(corners)
        except InvalidOption as e:
            msg = str(e)
            if not msg.startswith("footprint '"):
                # "footprint rect LENGTH and ..." -> "footprint 'rect:0,1': LENGTH and ..."
                msg = f"footprint {spec!r}: " + msg.split(" ", 2)[2]
            raise InvalidOption(msg) from None
        raise InvalidOption(f"footprint {spec!r}: unknown kind {kind!r}; write {FOOTPRINT_SYNTAX}")

    # -- measures ----------------------------------------------------------------------
    @property
    def is_disc(self) -> bool:
        """Whether the footprint is a disc (or a point)."""
        return self.kind == "disc"

    @property
    def circumscribed_radius(self) -> float:
        """The farthest any point of the footprint is from the pose point."""
        if self.is_disc:
            return self.radius
        return float(np.max(np.hypot(self.vertices[:, 0], self.vertices[:, 1])))

    @property
    def inscribed_radius(self) -> float:
        """The largest disc about the pose point inside the footprint (0 if it lies outside)."""
        if self.is_disc:
            return self.radius
        v = self.vertices
        if not _inside(0.0, 0.0, v[:, 0], v[:, 1]):
            return 0.0
        w = np.roll(v, -1, axis=0)
        return float(min(_point_segment(0.0, 0.0, a[0], a[1], b[0], b[1])
                         for a, b in zip(v, w, strict=True)))

    @property
    def area(self) -> float:
        """The footprint's area."""
        if self.is_disc:
            return math.pi * self.radius ** 2
        x, y = self.vertices[:, 0], self.vertices[:, 1]
        return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))

    @property
    def spec(self) -> str:
        """The text :meth:`parse` reads back."""
        if self.is_disc:
            return f"disc:{self.radius:g}"
        v = self.vertices
        if self.kind == "rect":
            length = float(v[0, 0] - v[2, 0])
            width = float(v[1, 1] - v[0, 1])
            off = float(v[0, 0] + v[2, 0]) / 2.0
            return f"rect:{length:g},{width:g}" + (f",{off:g}" if off else "")
        return "polygon:" + ";".join(f"{x:g},{y:g}" for x, y in v)

    @property
    def cover(self) -> NDArray[np.float64]:
        """Discs ``(x, y, r)`` in the robot's frame whose union holds the footprint.

        Along the longer side of its bounding box, as many as its length over its
        width (rounded up): a long robot near a wall is found free by their clearance
        alone, without testing squares. Empty for a disc.

        Examples
        --------
        >>> Footprint.rect(4.0, 2.0, 1.0).cover.round(4).tolist()
        [[0.0, 0.0, 1.4142], [2.0, 0.0, 1.4142]]
        """
        got = self.__dict__.get("_cover")
        if got is not None:
            return got
        if self.is_disc:
            out = np.zeros((0, 3))
        else:
            x0, y0 = self.vertices.min(axis=0)
            x1, y1 = self.vertices.max(axis=0)
            along_x = (x1 - x0) >= (y1 - y0)
            long, short = (x1 - x0, y1 - y0) if along_x else (y1 - y0, x1 - x0)
            n = max(1, math.ceil(long / short - 1e-9))
            a = long / n
            r = math.hypot(a / 2.0, short / 2.0)
            t = (np.arange(n) + 0.5) * a
            if along_x:
                out = np.column_stack([x0 + t, np.full(n, (y0 + y1) / 2.0), np.full(n, r)])
            else:
                out = np.column_stack([np.full(n, (x0 + x1) / 2.0), y0 + t, np.full(n, r)])
        out = np.ascontiguousarray(out, dtype=np.float64)
        out.setflags(write=False)
        self.__dict__["_cover"] = out
        return out

    def scaled(self, k: float) -> Footprint:
        """The footprint in other units (``k`` = new units per old: ``1 / resolution``)."""
        if self.is_disc:
            return Footprint("disc", self.radius * k, self.vertices)
        v = self.vertices * float(k)
        v.setflags(write=False)
        return Footprint(self.kind, 0.0, v)

    def outline(self, pose: ArrayLike, *, y_down: bool = True) -> NDArray[np.float64]:
        """The footprint's boundary at ``pose = (x, y, theta)``.

        Polygon corners (m, 2) or 48 points of the circle; in cell coordinates (``y``
        down the rows, ``theta`` counter-clockwise as drawn) or, with ``y_down=False``,
        in a frame with ``y`` up (metres).
        """
        x, y, th = (float(v) for v in np.asarray(pose, dtype=np.float64)[:3])
        if self.is_disc:
            a = np.linspace(0.0, 2.0 * math.pi, 48, endpoint=False)
            return np.stack([x + self.radius * np.cos(a), y + self.radius * np.sin(a)], axis=1)
        c, s = math.cos(th), math.sin(th)
        v = self.vertices
        sign = -1.0 if y_down else 1.0
        return np.stack([x + c * v[:, 0] - s * v[:, 1],
                         y + sign * (s * v[:, 0] + c * v[:, 1])], axis=1)


# --- the compiled test ------------------------------------------------------------------

@njit(cache=True)
def _point_box(px: float, py: float, x0: float, y0: float, x1: float, y1: float) -> float:
    dx = max(x0 - px, 0.0, px - x1)
    dy = max(y0 - py, 0.0, py - y1)
    return math.sqrt(dx * dx + dy * dy)


@njit(cache=True)
def _point_segment(px: float, py: float, ax: float, ay: float, bx: float, by: float) -> float:
    ex, ey = bx - ax, by - ay
    ll = ex * ex + ey * ey
    t = 0.0 if ll == 0.0 else max(0.0, min(1.0, ((px - ax) * ex + (py - ay) * ey) / ll))
    qx, qy = ax + t * ex - px, ay + t * ey - py
    return math.sqrt(qx * qx + qy * qy)


@njit(cache=True)
def _clip(ax: float, ay: float, bx: float, by: float,
          x0: float, y0: float, x1: float, y1: float) -> tuple[float, float]:
    """Liang-Barsky: the segment's parameters ``t0 <= t1`` in the closed box (else none)."""
    t0, t1 = 0.0, 1.0
    dx, dy = bx - ax, by - ay
    for k in range(4):
        if k == 0:
            p, q = -dx, ax - x0
        elif k == 1:
            p, q = dx, x1 - ax
        elif k == 2:
            p, q = -dy, ay - y0
        else:
            p, q = dy, y1 - ay
        if p == 0.0:
            if q < 0.0:
                return 1.0, 0.0
        else:
            r = q / p
            if p < 0.0:
                if r > t1:
                    return 1.0, 0.0
                t0 = max(t0, r)
            else:
                if r < t0:
                    return 1.0, 0.0
                t1 = min(t1, r)
    return t0, t1


@njit(cache=True)
def _inside(px: float, py: float, vx: NDArray[np.float64], vy: NDArray[np.float64]) -> bool:
    """Crossing number: the point strictly inside the polygon (boundary: either answer)."""
    m = len(vx)
    inside = False
    j = m - 1
    for i in range(m):
        if (vy[i] > py) != (vy[j] > py):
            xc = vx[i] + (py - vy[i]) * (vx[j] - vx[i]) / (vy[j] - vy[i])
            if px < xc:
                inside = not inside
        j = i
    return inside


@njit(cache=True)
def _segment_box(ax: float, ay: float, bx: float, by: float,
                 x0: float, y0: float, x1: float, y1: float) -> float:
    """Distance from a segment to a closed box (0 when they meet)."""
    t0, t1 = _clip(ax, ay, bx, by, x0, y0, x1, y1)
    if t0 <= t1:
        return 0.0
    d = min(_point_box(ax, ay, x0, y0, x1, y1), _point_box(bx, by, x0, y0, x1, y1))
    d = min(d, _point_segment(x0, y0, ax, ay, bx, by), _point_segment(x1, y0, ax, ay, bx, by))
    return min(d, _point_segment(x0, y1, ax, ay, bx, by), _point_segment(x1, y1, ax, ay, bx, by))


@njit(cache=True)
def _square_hit(wx: NDArray[np.float64], wy: NDArray[np.float64], radius: float,
                px: float, py: float, cx: float, cy: float, pad: float, closed: bool) -> bool:
    """Whether the placed footprint hits the unit square centred at ``cx, cy``.

    The footprint is the polygon ``wx, wy``, or the disc about ``px, py`` without corners.
    """
    x0, y0, x1, y1 = cx - 0.5, cy - 0.5, cx + 0.5, cy + 0.5
    m = len(wx)
    if m == 0:
        d = _point_box(px, py, x0, y0, x1, y1)
        reach = radius + pad
        if closed:
            return d <= reach
        if reach == 0.0:
            return x0 < px < x1 and y0 < py < y1
        return d < reach
    if not closed:
        # overlap of positive area: an edge through the open square, or the square inside
        j = m - 1
        for i in range(m):
            t0, t1 = _clip(wx[j], wy[j], wx[i], wy[i], x0, y0, x1, y1)
            if t0 < t1:
                tm = 0.5 * (t0 + t1)
                mx = wx[j] + tm * (wx[i] - wx[j])
                my = wy[j] + tm * (wy[i] - wy[j])
                if x0 < mx < x1 and y0 < my < y1:
                    return True
            j = i
        if _inside(cx, cy, wx, wy):
            return True
        if pad == 0.0:
            return False
    elif _inside(cx, cy, wx, wy):
        return True
    d = math.inf
    j = m - 1
    for i in range(m):
        d = min(d, _segment_box(wx[j], wy[j], wx[i], wy[i], x0, y0, x1, y1))
        j = i
    return d <= pad if closed else d < pad


@njit(cache=True)
def _pose_hits(blocked: NDArray[np.bool_], clear: NDArray[np.float64],
               vx: NDArray[np.float64], vy: NDArray[np.float64], radius: float,
               reach: float, x: float, y: float, th: float, pad: float, closed: bool,
               wx: NDArray[np.float64], wy: NDArray[np.float64],
               cover: NDArray[np.float64]) -> bool:
    h, w = blocked.shape
    ix, iy = math.floor(x + 0.5), math.floor(y + 0.5)
    if 0 <= ix < w and 0 <= iy < h:
        off = math.sqrt((x - ix) ** 2 + (y - iy) ** 2)
        if clear[iy, ix] - off > reach + pad + 1e-9:
            return False  # nothing within reach: no square to look at
    m = len(vx)
    c, s = math.cos(th), math.sin(th)
    if len(cover):
        # the discs that cover the footprint, each clear of every square: free
        free = True
        for j in range(len(cover)):
            cx = x + c * cover[j, 0] - s * cover[j, 1]
            cy = y - s * cover[j, 0] - c * cover[j, 1]
            jx, jy = math.floor(cx + 0.5), math.floor(cy + 0.5)
            if not (0 <= jx < w and 0 <= jy < h):
                free = False
                break
            off = math.sqrt((cx - jx) ** 2 + (cy - jy) ** 2)
            if clear[jy, jx] - off <= cover[j, 2] + pad + 1e-9:
                free = False
                break
        if free:
            return False
    if m == 0:
        xmin, xmax, ymin, ymax = x - radius, x + radius, y - radius, y + radius
    else:
        xmin = ymin = math.inf
        xmax = ymax = -math.inf
        for k in range(m):
            wx[k] = x + c * vx[k] - s * vy[k]
            wy[k] = y - s * vx[k] - c * vy[k]      # rows grow downwards
            xmin, xmax = min(xmin, wx[k]), max(xmax, wx[k])
            ymin, ymax = min(ymin, wy[k]), max(ymax, wy[k])
    # the squares that may touch the bounding box (square i spans [i - 0.5, i + 0.5])
    i0 = math.ceil(xmin - pad - 0.5 - 1e-9)
    i1 = math.floor(xmax + pad + 0.5 + 1e-9)
    j0 = math.ceil(ymin - pad - 0.5 - 1e-9)
    j1 = math.floor(ymax + pad + 0.5 + 1e-9)
    for j in range(j0, j1 + 1):
        for i in range(i0, i1 + 1):
            if 0 <= i < w and 0 <= j < h and not blocked[j, i]:
                continue
            if _square_hit(wx[:m], wy[:m], radius, x, y, float(i), float(j), pad, closed):
                return True
    return False


@njit(cache=True)
def _poses_hits(blocked: NDArray[np.bool_], clear: NDArray[np.float64],
                vx: NDArray[np.float64], vy: NDArray[np.float64], radius: float, reach: float,
                poses: NDArray[np.float64], pad: float, closed: bool,
                first_only: bool, cover: NDArray[np.float64]) -> NDArray[np.bool_]:
    n = len(poses)
    out = np.zeros(n, dtype=np.bool_)
    wx = np.empty(max(len(vx), 1))
    wy = np.empty(max(len(vx), 1))
    for k in range(n):
        if _pose_hits(blocked, clear, vx, vy, radius, reach, poses[k, 0], poses[k, 1],
                      poses[k, 2], pad, closed, wx, wy, cover):
            out[k] = True
            if first_only:
                break
    return out


def _as_poses(poses: ArrayLike) -> NDArray[np.float64]:
    p = np.ascontiguousarray(poses, dtype=np.float64)
    if p.ndim == 1:
        p = p.reshape(1, -1)
    if p.ndim != 2 or p.shape[1] != 3:
        raise InvalidOption(f"poses must be (x, y, theta) rows, shape (n, 3); got {p.shape}")
    if not np.all(np.isfinite(p)):
        raise InvalidOption("a pose is not a finite number")
    return p


def poses_collide(blocked: NDArray[np.bool_], clear: NDArray[np.float64],
                  footprint: Footprint, poses: ArrayLike, *, pad: float = 0.0,
                  closed: bool = True, first_only: bool = False) -> NDArray[np.bool_]:
    """Which poses collide: ``(x, y, theta)`` in continuous cell coordinates.

    ``x`` along the columns, ``y`` down the rows, ``theta`` in radians counter-clockwise
    *as the map is drawn* (0 faces the last column, pi/2 the first row): the one
    convention of every (x, y, theta) planner, in cells and (with ``y`` up) in metres.

    Parameters
    ----------
    blocked : ndarray of bool, shape (H, W)
        The obstacle cells (everything off the map counts as blocked).
    clear : ndarray of float, shape (H, W)
        :func:`navlab.cspace.clearance_cells` of that map with ``edge_is_wall=True``
        (the fast path; pass zeros to test every pose square by square).
    footprint : Footprint
        In cells (``y`` to the robot's left).
    pad : float
        Grow the footprint by this much (cells).
    closed : bool
        Touching counts (the default, the inflation rule); else overlap of positive area.
    first_only : bool
        Stop at the first collision (the rest stay False).

    Examples
    --------
    >>> occ = np.zeros((5, 5), bool); occ[2, 4] = True
    >>> fp = Footprint.rect(2.0, 1.0)
    >>> poses_collide(occ, np.zeros((5, 5)), fp, [(2.0, 2.0, 0.0), (2.0, 2.0, 1.5708),
    ...                                          (2.5, 2.0, 0.0)]).tolist()
    [False, False, True]
    """
    p = _as_poses(poses)
    b = np.ascontiguousarray(blocked, dtype=np.bool_)
    c = np.ascontiguousarray(clear, dtype=np.float64)
    v = footprint.vertices
    return _poses_hits(b, c, np.ascontiguousarray(v[:, 0]), np.ascontiguousarray(v[:, 1]),
                       footprint.radius, footprint.circumscribed_radius, p, float(pad),
                       bool(closed), bool(first_only), footprint.cover)


def motion_step(footprint: Footprint, step: float) -> tuple[float, float]:
    """How far the pose point may drive (``ds``) or turn (``dtheta``) between two samples.

    So that no point of the footprint moves more than ``step``: each alone uses it all.

    Examples
    --------
    >>> ds, dth = motion_step(Footprint.rect(4.0, 2.0), 0.5)
    >>> ds, round(dth, 4)
    (0.5, 0.2236)
    """
    rho = footprint.circumscribed_radius
    return float(step), (float(step) / rho if rho > 0 else math.inf)


def footprint_kernel(footprint: Footprint, theta: float, *, pad: float = 0.0) -> NDArray[np.bool_]:
    """The offsets ``(dx, dy)`` of the squares the footprint at ``(0, 0, theta)`` touches.

    A boolean image centred on the pose point.

    The C-space slice of heading ``theta`` is the obstacles dilated by this kernel
    (:func:`navlab.cspace.heading_slices`): cell ``c`` is blocked exactly when the
    footprint at ``(c, theta)`` touches an obstacle square.

    Examples
    --------
    >>> footprint_kernel(Footprint.disc(0.5), 0.0).astype(int)
    array([[0, 1, 0],
           [1, 1, 1],
           [0, 1, 0]])
    """
    reach = footprint.circumscribed_radius + pad
    n = math.ceil(reach + 0.5)
    ys, xs = np.mgrid[-n:n + 1, -n:n + 1]
    v = footprint.vertices
    vx, vy = np.ascontiguousarray(v[:, 0]), np.ascontiguousarray(v[:, 1])
    wx, wy = np.empty(max(len(vx), 1)), np.empty(max(len(vx), 1))
    c, s = math.cos(theta), math.sin(theta)
    for k in range(len(vx)):
        wx[k], wy[k] = c * vx[k] - s * vy[k], -(s * vx[k] + c * vy[k])
    out = np.zeros(xs.shape, dtype=bool)
    m = len(vx)
    for j in range(out.shape[0]):
        for i in range(out.shape[1]):
            out[j, i] = _square_hit(wx[:m], wy[:m], footprint.radius + 1e-9 * (m == 0), 0.0, 0.0,
                                    float(xs[j, i]), float(ys[j, i]), pad + 1e-9 * (m > 0), True)
    rows = np.flatnonzero(out.any(axis=1))
    cols = np.flatnonzero(out.any(axis=0))
    k = max(n - rows[0], rows[-1] - n, n - cols[0], cols[-1] - n) if len(rows) else 0
    return out[n - k:n + k + 1, n - k:n + k + 1]
