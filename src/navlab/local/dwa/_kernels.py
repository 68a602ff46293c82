r"""The compiled core of the Dynamic Window Approach: every candidate's curve at once.

For each candidate velocity the robot's centre follows a circle (or a line) if the
velocity is held. Against a set of obstacle points, each with its own clearance
radius (robot radius + safety margin + the obstacle's own size), the kernel computes

* ``dist``: the arc length along the curve to the first contact, the ``dist(v, omega)``
  of Fox, Burgard and Thrun (1997), exact (circle/circle and line/circle
  intersections), ``inf`` when there is none within ``dist_cap``;
* the pose at the end of the horizon, or at the contact if that comes first;
* the least distance from the (truncated) trajectory to the goal.

Units are metres and seconds in the world frame.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from navlab.core.jit import njit
from navlab.local.dwa import critics

_TWO_PI = 2.0 * math.pi
#: |omega| below this (rad/s) is a straight line.
_W_EPS = 1e-9
#: Radians added to the angular pre-test's bound, so that rounding never drops a contact.
_ANGLE_SLACK = 1e-7


@njit(cache=True, nogil=True, inline="always")
def _first_above(a: Any, n: int, x: float, right: bool) -> int:  # pragma: no cover
    """The first index of the sorted ``a[:n]`` whose value is ``>= x`` (``> x`` if ``right``).

    ``np.searchsorted``, inlined: numba's own is far slower on a scalar (~100 ns a call).
    """
    lo = 0
    hi = n
    while lo < hi:
        mid = (lo + hi) >> 1
        if a[mid] < x or (right and a[mid] == x):
            lo = mid + 1
        else:
            hi = mid
    return lo


@njit(cache=True, nogil=True, inline="always")
def _angle_bound(theta: float, st: float, ct: float, sg: float,
                 cg: float) -> tuple[int, float, float]:  # pragma: no cover - compiled
    """The angular pre-test of a left turn that sweeps ``theta`` (``0 < theta < 2 pi``).

    ``st, ct`` are ``sin, cos theta``; ``sg, cg`` those of ``gamma_max`` (``0, -1``
    for ``pi``). Returns ``(kind, ubx, uby)``, ``u(beta) = (ubx, uby)`` for ``beta =
    theta + gamma_max`` (turned on by ``_ANGLE_SLACK``): kind 1 when ``beta <= pi``
    (reject ``P - C`` outside the sector ``[0, beta]``), 2 when ``pi < beta < 2 pi``
    (reject it inside ``(beta, 2 pi)``), 0 when ``beta >= 2 pi`` (reject nothing).
    Sines and cosines by angle addition; the kind from them (``theta + gamma <= pi``
    exactly when ``theta <= pi`` and ``cos theta >= -cos gamma``; ``theta + gamma <
    2 pi`` when ``theta < pi`` and ``gamma <= pi / 2``, or ``cos theta < cos gamma``).
    """
    sb = st * cg + ct * sg
    cb = ct * cg - st * sg
    ubx = sb + _ANGLE_SLACK * cb
    uby = -(cb - _ANGLE_SLACK * sb)
    if theta <= math.pi and ct >= -cg:
        return 1, ubx, uby
    # (kept 1e-6 clear of 2 pi, where the turned-on bound would wrap round)
    if theta < math.pi - 1e-6 or (cg > 0.0 and (theta < math.pi or ct < cg - 1e-6)):
        return 2, ubx, uby
    return 0, 0.0, 0.0


@njit(cache=True, nogil=True, inline="always")
def _live(nxt: Any, t: int) -> int:  # pragma: no cover - compiled
    """The first index ``>= t`` not linked past in ``nxt`` (links halved on the way)."""
    while nxt[t] != t:
        nxt[t] = nxt[nxt[t]]
        t = nxt[t]
    return t


@njit(cache=True, nogil=True, fastmath={"contract", "arcp", "afn", "reassoc"})
def evaluate(cands: Any, holonomic: bool, x: float, y: float, th: float, horizon: float,
             ox: Any, oy: Any, re: float, dist_cap: float, gx: float,
             gy: float, goal_tol: float = 1.0) -> Any:  # pragma: no cover - compiled
    """Evaluate every candidate (see the module notes).

    ``cands`` rows are ``(v, omega, 0)`` for a differential drive and
    ``(vx, vy, omega)`` for a holonomic robot; ``re`` is the clearance radius of every
    obstacle point. A candidate's ``dist`` is looked for up to
    ``max(dist_cap, speed * horizon)`` (``inf`` beyond). Returns an ``(n, 6)`` array of
    ``(dist, end_x, end_y, end_theta, goal_min, speed)``; ``goal_min`` is exact where it
    is within ``goal_tol`` of the goal (the start's distance where the trajectory
    cannot come that near).

    The points are taken into the robot's frame (heading along +x) once and sorted
    nearest first; a curve is mirrored into a forward left turn, whose circle is
    centred at ``(0, rho)``. A point can touch such a curve only when ``rho`` lies in
    an interval of radii fixed by the point (the band that the clearance disc sweeps),
    so with each mirror side's curves sorted by radius a point meets exactly its run
    of curves (two binary searches) and the others never see it; each curve takes its
    points nearest first and ignores those whose ``|P| - re`` (a lower bound on the arc
    length to any contact) is already past its best contact.
    """
    n = cands.shape[0]
    out = np.empty((n, 6), dtype=np.float64)
    m_all = ox.shape[0]
    cs = math.cos(th)
    sn = math.sin(th)
    re2 = re * re
    reach = 0.0
    for c in range(n):
        sp = math.sqrt(cands[c, 0] ** 2 + cands[c, 1] ** 2) if holonomic else abs(cands[c, 0])
        reach = max(reach, sp * horizon)
    reach = max(reach, dist_cap) + re
    # robot-frame points that some curve can reach, nearest first; those whose
    # clearance disc the robot is already in (within its safety margin, say) block
    # only the motions that close in on them, so that the robot can always back off
    qx_all = np.empty(m_all)
    qy_all = np.empty(m_all)
    dn_all = np.empty(m_all)
    m = 0
    ix = np.empty(m_all, dtype=np.float64)
    iy = np.empty(m_all, dtype=np.float64)
    mi = 0
    for k in range(m_all):
        dx = ox[k] - x
        dy = oy[k] - y
        d2 = dx * dx + dy * dy
        if d2 < re2:
            ix[mi] = cs * dx + sn * dy
            iy[mi] = -sn * dx + cs * dy
            mi += 1
        elif d2 <= reach * reach:
            qx_all[m] = cs * dx + sn * dy
            qy_all[m] = -sn * dx + cs * dy
            dn_all[m] = d2
            m += 1
    order = np.argsort(dn_all[:m])
    qx = qx_all[:m][order]
    qy = qy_all[:m][order]
    n2 = dn_all[:m][order]
    lower = np.sqrt(n2) - re
    goal_d = math.sqrt((gx - x) ** 2 + (gy - y) ** 2)
    goal_reach = goal_tol
    # per candidate: speed, reach, the direction of motion (robot frame), and for a
    # curve its radius, its mirror into a forward left turn and its sweep (the angle
    # theta turned within the reach, with its sine and cosine when below a full turn)
    speeds = np.empty(n)
    caps = np.empty(n)
    dists = np.full(n, np.inf)
    uxs = np.empty(n)
    uys = np.empty(n)
    rhos = np.zeros(n)
    thetas = np.empty(n)
    cthetas = np.empty(n)
    sthetas = np.empty(n)
    side = np.full(n, -1, dtype=np.int64)
    for c in range(n):
        if holonomic:
            vx = cands[c, 0]
            vy = cands[c, 1]
            speed = math.sqrt(vx * vx + vy * vy)
            v = speed
            w = cands[c, 2]
        else:
            v = cands[c, 0]
            w = cands[c, 1]
            speed = abs(v)
        speeds[c] = speed
        if speed == 0.0:
            continue
        cap = max(dist_cap, speed * horizon)
        caps[c] = cap
        if holonomic:
            uxs[c] = (cs * vx + sn * vy) / speed
            uys[c] = (-sn * vx + cs * vy) / speed
        else:
            uxs[c] = 1.0 if v > 0.0 else -1.0
            uys[c] = 0.0
        for q in range(mi):
            if ix[q] * uxs[c] + iy[q] * uys[c] > 0.0:
                dists[c] = 0.0
                break
        if holonomic or abs(w) <= _W_EPS:
            continue
        rho = abs(v / w)
        rhos[c] = rho
        # the mirror: x flips when reversing, y when the turn (once going forwards) is
        # to the right; side = 2 * (reversing) + (turning right)
        side[c] = (0 if v > 0.0 else 2) + (0 if v * w > 0.0 else 1)
        theta = cap / rho
        thetas[c] = theta
        if theta < _TWO_PI:
            cthetas[c] = math.cos(theta)
            sthetas[c] = math.sin(theta)
    # straight lines: each on its own, nearest point first, until the best contact
    for c in range(n):
        if speeds[c] == 0.0 or side[c] >= 0 or dists[c] == 0.0:
            continue
        ux = uxs[c]
        uy = uys[c]
        dist = np.inf
        cap = caps[c]
        for q in range(m):
            if lower[q] >= dist or lower[q] > cap:
                break
            along = qx[q] * ux + qy[q] * uy
            if along <= 0.0:
                continue
            perp2 = n2[q] - along * along
            if perp2 < re2:
                s = along - math.sqrt(re2 - perp2)
                if s < dist:
                    dist = max(s, 0.0)
        dists[c] = dist
    # curves: a point P (mirrored) is in the band that the clearance disc sweeps along
    # the circle of radius rho centred at (0, rho) when (rho - re)^2 < |P - C|^2 <
    # (rho + re)^2, that is (with A = |P|^2 - re^2 > 0, P outside the disc)
    #   rho > A / (2 (P_y + re))   and, when P_y > re,   rho < A / (2 (P_y - re)):
    # an interval of radii. With the curves of each mirror side sorted by radius, a
    # point's curves are a contiguous run (two binary searches), and visiting the
    # points nearest first gives every curve its band points nearest first, as a
    # per-curve scan would, without testing the others.
    # Before the exact test, a cheap one on the angle: a point P, seen from the circle's
    # centre C at angle phi (from the start, turning left: u(a) = (sin a, -cos a)),
    # is entered by the disc at phi - gamma, gamma <= gamma_max (sin gamma_max =
    # re / rho; pi when rho <= re), so no contact comes within the sweep theta when phi
    # lies in (beta, 2 pi), beta = theta + gamma_max (:func:`_angle_bound`). The
    # curves of each side are copied in radius order, contiguous for the inner loop,
    # and their contacts copied back.
    order_c = np.argsort(rhos)
    for sd in range(4):
        cnt = 0
        for c in range(n):
            if side[c] == sd:
                cnt += 1
        if cnt == 0:
            continue
        ids = np.empty(cnt, dtype=np.int64)
        rs = np.empty(cnt)
        cap_s = np.empty(cnt)
        dist_s = np.empty(cnt)
        th_s = np.empty(cnt)
        cth_s = np.empty(cnt)
        sth_s = np.empty(cnt)
        sgm_s = np.empty(cnt)
        cgm_s = np.empty(cnt)
        kind_s = np.zeros(cnt, dtype=np.int64)
        ubx_s = np.empty(cnt)
        uby_s = np.empty(cnt)
        nxt = np.arange(cnt + 1)
        k = 0
        cap_max = 0.0
        for j in range(n):
            c = order_c[j]
            if side[c] != sd:
                continue
            ids[k] = c
            rho = rhos[c]
            rs[k] = rho
            cap_s[k] = caps[c]
            dist_s[k] = dists[c]
            theta = thetas[c]
            th_s[k] = theta
            cth_s[k] = cthetas[c] if theta < math.pi else -2.0
            sth_s[k] = sthetas[c] if theta < math.pi else 0.0
            if rho > re:
                sgm = re / rho
                cgm = math.sqrt(1.0 - sgm * sgm)
            else:
                sgm = 0.0
                cgm = -1.0
            sgm_s[k] = sgm
            cgm_s[k] = cgm
            if theta < _TWO_PI:
                kind_s[k], ubx_s[k], uby_s[k] = _angle_bound(theta, sthetas[c], cthetas[c],
                                                             sgm, cgm)
            cap_max = max(cap_max, caps[c])
            k += 1
        mx = 1.0 if sd < 2 else -1.0
        my = 1.0 if sd % 2 == 0 else -1.0
        for q in range(m):
            lq = lower[q]
            if lq > cap_max:
                break
            px = mx * qx[q]
            py = my * qy[q]
            if py + re <= 0.0:
                continue  # below the band of every left turn
            a2 = 0.5 * (n2[q] - re2)
            r_lo = a2 / (py + re) * (1.0 - 1e-12)
            lo_i = _first_above(rs, cnt, r_lo, False)
            hi_i = cnt
            if py > re:
                hi_i = _first_above(rs, cnt, a2 / (py - re) * (1.0 + 1e-12), True)
            # the live curves of the run: a curve whose contact (or reach) is already
            # nearer than this point's lower bound is settled for every later point
            # too (they come nearest first), so it is linked past for good
            t = _live(nxt, lo_i)
            while t < hi_i:
                dist = dist_s[t]
                if lq >= dist or lq > cap_s[t]:
                    nxt[t] = t + 1
                    t = _live(nxt, t + 1)
                    continue
                here = t
                t = _live(nxt, t + 1)
                rho = rs[here]
                vy = py - rho
                kd = kind_s[here]
                if kd == 1 and (px < 0.0 or px * uby_s[here] - vy * ubx_s[here] < 0.0):
                    continue
                if kd == 2 and px < 0.0 and ubx_s[here] * vy - uby_s[here] * px > 0.0:
                    continue
                # in the band: |d - rho| < re, d = |P - C|; with d - rho taken as
                # (|P|^2 - 2 rho P_y) / (d + rho) and 1 - cos(gamma) as (re^2 -
                # (d - rho)^2) / (2 rho d), there is no cancellation even when rho is
                # huge (a nearly straight curve), where cos(gamma) itself is 1 - tiny
                d = math.sqrt(px * px + vy * vy)
                dd = (n2[q] - 2.0 * rho * py) / (d + rho)
                omc = (re - dd) * (re + dd) / (2.0 * rho * d)
                if omc <= 0.0:
                    continue
                # the contact angle, without trigonometry until it counts: with u the
                # unit vector from the centre to the point, the disc is entered at u
                # turned back by gamma, e = (ex, ey); from the start (0, -1) that is
                # a turn of a = atan2(ex, -ey), within a sweep theta < pi exactly when
                # ex >= 0 and sin(theta - a) >= 0 (accurate for small angles too)
                if omc < 2.0:
                    cg = 1.0 - omc
                    sg = math.sqrt(omc * (2.0 - omc))
                else:
                    cg = -1.0
                    sg = 0.0
                ux_ = px / d
                uy_ = vy / d
                ex = ux_ * cg + uy_ * sg
                ey = -ux_ * sg + uy_ * cg
                ctheta = cth_s[here]
                if ctheta > -2.0 and not (ex >= 0.0 and sth_s[here] * -ey - ctheta * ex >= 0.0):
                    continue
                s = rho * (math.atan2(ex, -ey) % _TWO_PI)
                if s < dist:
                    dist_s[here] = s
                    a_new = s / rho
                    if a_new < th_s[here]:
                        # the sweep ends at the contact, whose direction from the
                        # centre is e = u(a_new) = (sin a_new, -cos a_new)
                        th_s[here] = a_new
                        cth_s[here] = -ey if a_new < math.pi else -2.0
                        sth_s[here] = ex
                        kind_s[here], ubx_s[here], uby_s[here] = _angle_bound(
                            a_new, ex, -ey, sgm_s[here], cgm_s[here])
        for t in range(cnt):
            dists[ids[t]] = dist_s[t]
    for c in range(n):
        speed = speeds[c]
        if holonomic:
            w = cands[c, 2]
            v = speed
        else:
            v = cands[c, 0]
            w = cands[c, 1]
        if speed == 0.0:
            out[c, 0] = np.inf
            out[c, 1] = x
            out[c, 2] = y
            out[c, 3] = th + w * horizon
            out[c, 4] = goal_d
            out[c, 5] = 0.0
            continue
        cap = caps[c]
        straight = side[c] < 0
        ux = uxs[c]
        uy = uys[c]
        rho = rhos[c]
        dist = dists[c]
        if not straight and dist > _TWO_PI * rho:
            dist = np.inf  # a full turn without contact: never
        if dist > cap:
            dist = np.inf
        s_end = min(speed * horizon, dist)
        t_end = s_end / speed
        # the closest approach to the goal matters only when it can be near
        near_goal = goal_d <= s_end + goal_reach
        # end pose (world frame) and the least distance to the goal along [0, t_end]
        if straight:
            wx = cs * ux - sn * uy
            wy = sn * ux + cs * uy
            ex = x + wx * s_end
            ey = y + wy * s_end
            eth = th + w * t_end if holonomic else th
            gm = goal_d
            if near_goal:
                a = (gx - x) * wx + (gy - y) * wy
                a = min(max(a, 0.0), s_end)
                gm = math.sqrt((gx - x - a * wx) ** 2 + (gy - y - a * wy) ** 2)
        else:
            rs = v / w
            eth = th + w * t_end
            ex = x + rs * (math.sin(eth) - sn)
            ey = y - rs * (math.cos(eth) - cs)
            gm = goal_d
            if near_goal:
                ccx = x - rs * sn
                ccy = y + rs * cs
                psi0 = math.atan2(y - ccy, x - ccx)
                dgx = gx - ccx
                dgy = gy - ccy
                dg = math.sqrt(dgx * dgx + dgy * dgy)
                gm = min(gm, math.sqrt((gx - ex) ** 2 + (gy - ey) ** 2))
                swept = abs(w) * t_end
                bg = math.atan2(dgy, dgx)
                ang = (bg - psi0) % _TWO_PI if w > 0.0 else (psi0 - bg) % _TWO_PI
                if ang <= swept:
                    gm = min(gm, abs(dg - rho))
        out[c, 0] = dist
        out[c, 1] = ex
        out[c, 2] = ey
        out[c, 3] = eth
        out[c, 4] = gm
        out[c, 5] = speed
    return out


# ------------------------------------------------------------ moving obstacles
# A moving obstacle is a disc predicted at constant velocity with a radius growing
# linearly with the time ahead: centre q + t u, radius r + g t (r here is the sum of
# the robot's clearance radius and the obstacle's own). A trajectory p(t) is in
# contact with it when the gap f(t) = |p(t) - q - t u| - r - g t is <= 0.
#
# The trajectory is sampled at knots (exact points); between two knots t_a, t_b it is
# its chord, traversed linearly in time, within e = K (t_b - t_a)^2 / 8 of the true
# point at every instant (the interpolation error of a curve with |p''| <= K). The
# mover is linear, so on the chord the relative position is affine in time and the
# chord's gap fc is convex: |affine| minus linear. The true gap lies in fc +- e, and
# both the first root of fc = +e (a lower bound on the contact: "inflated") and of
# fc = -e (an upper bound, when it exists: "deflated") are quadratics. A bracket of
# width w shrinks to about K w^2 / (4 |f'|) when re-sampled at its ends: the contact
# converges quadratically. A straight line has K = 0: one quadratic is exact.

#: Knots per horizon of the space-time check (the held curve is its chords between
#: them, within |v omega| (horizon / _KNOTS)^2 / 8: 7 mm at 0.6 m/s, 1.5 rad/s, 3 s).
_KNOTS = 12
#: Bracketing rounds of :func:`_resolve` before it answers its lower bound.
_RESOLVE_ITERS = 200
#: How many candidates :func:`select_window` checks one by one (best first) before it
#: checks all that are left at once.
_LAZY = 24
#: Columns of a prepared mover row (:func:`prepare_movers`).
MOVER_COLUMNS = ("qx", "qy", "ux", "uy", "r", "g", "speed", "index")


@njit(cache=True, nogil=True)
def _point(x: float, y: float, ch: float, sh: float, v: float, w: float, dt: float,
           ts: float, t: float) -> tuple[float, float]:  # pragma: no cover - compiled
    """The centre at time ``t`` of a held-then-braked curve.

    The velocity ``(v, w)`` from ``(x, y)`` heading ``(ch, sh)`` (cosine, sine) is held
    for ``dt`` seconds, then both fall linearly to 0 in ``ts`` seconds (the braking of
    :func:`navlab.local.dwa.window.brake`): the robot stays on its curve, at the point
    the held motion reaches at ``tau = dt + s - s^2 / (2 ts)``, ``s = t - dt`` (``dt =
    inf``: held throughout). The point is the chord ``v tau sinc(w tau / 2)`` at
    ``h + w tau / 2`` (no cancellation at small ``w``).
    """
    tau = t
    if t > dt:
        s = t - dt
        tau = dt + 0.5 * ts if s >= ts else dt + s - 0.5 * s * s / ts
    a = 0.5 * w * tau
    if a == 0.0:
        ca = 1.0
        sa = 0.0
        sinc = 1.0
    else:
        sa = math.sin(a)
        ca = math.cos(a)
        sinc = sa / a
    ln = v * tau * sinc
    return x + ln * (ch * ca - sh * sa), y + ln * (sh * ca + ch * sa)


@njit(cache=True, nogil=True)
def _chord_root(dx: float, dy: float, wx: float, wy: float, r: float, g: float,
                span: float) -> float:  # pragma: no cover - compiled
    """The first ``s`` in ``[0, span]`` with ``|d + s w| <= r + g s``, else -1.

    Squared (``r >= 0``): ``A s^2 + 2 B s + C <= 0`` with ``A = |w|^2 - g^2``,
    ``B = d . w - g r``, ``C = |d|^2 - r^2``; for ``C > 0`` the smallest non-negative
    root is ``C / (-B + sqrt(B^2 - A C))`` whatever the sign of ``A`` (none when that
    denominator is not positive).
    """
    if r <= 0.0:
        return -1.0
    c = dx * dx + dy * dy - r * r
    if c <= 0.0:
        return 0.0
    a = wx * wx + wy * wy - g * g
    b = dx * wx + dy * wy - g * r
    disc = b * b - a * c
    if disc < 0.0:
        return -1.0
    den = math.sqrt(disc) - b
    if den <= 0.0:
        return -1.0
    s = c / den
    return s if s <= span else -1.0


@njit(cache=True, nogil=True)
def _chord_min(dx: float, dy: float, wx: float, wy: float, r: float, g: float,
               span: float) -> float:  # pragma: no cover - compiled
    """``min |d + s w| - r - g s`` over ``s`` in ``[0, span]`` (a convex function).

    Where the derivative ``(a s + b) / |d + s w| - g`` vanishes: ``a s + b = g sqrt((a c
    - b^2) / (a - g^2))`` (``a = |w|^2``, ``b = d . w``, ``c = |d|^2``); at ``span``
    when ``a <= g^2`` (the gap never grows).
    """
    a = wx * wx + wy * wy
    if a <= g * g:
        s = span if g > 0.0 else 0.0
    else:
        b = dx * wx + dy * wy
        q = max(a * (dx * dx + dy * dy) - b * b, 0.0)
        s = (g * math.sqrt(q / (a - g * g)) - b) / a
        s = min(max(s, 0.0), span)
    ex = dx + s * wx
    ey = dy + s * wy
    return math.sqrt(ex * ex + ey * ey) - r - g * s


@njit(cache=True, nogil=True)
def _resolve(x: float, y: float, ch: float, sh: float, v: float, w: float, dt: float,
             ts: float, qx: float, qy: float, ux: float, uy: float, r: float, g: float,
             k2: float, a: float, b: float, pbx: float, pby: float,
             tol: float) -> float:  # pragma: no cover - compiled
    """The first contact in ``[a, b]`` with one mover, to ``tol`` seconds; inf if none.

    ``a`` is a lower bound (no contact before it), ``(pbx, pby)`` the point at ``b``.
    Each round samples the curve at both
    ends of the interval and takes its chord (``k2`` bounds ``|p''|``): no root of the
    inflated chord gap means no contact there; a root of the deflated one brackets the
    contact, and the bracket is re-sampled; neither (a graze within the chord's error)
    moves ``a`` up to the inflated root and halves the interval. The answer is never
    after the true contact (a touch within the tolerance counts).
    """
    pax, pay = _point(x, y, ch, sh, v, w, dt, ts, a)
    end = b
    certain = False
    for _ in range(_RESOLVE_ITERS):
        span = b - a
        dax = pax - qx - ux * a
        day = pay - qy - uy * a
        dbx = pbx - qx - ux * b
        dby = pby - qy - uy * b
        ra = r + g * a
        e = 0.0
        wx = 0.0
        wy = 0.0
        if span <= tol:
            # below the tolerance: the ends decide
            if math.sqrt(dbx * dbx + dby * dby) <= r + g * b or math.sqrt(
                    dax * dax + day * day) <= ra:
                return a
            s_lo = -1.0
        else:
            e = 0.125 * k2 * span * span
            wx = (dbx - dax) / span
            wy = (dby - day) / span
            s_lo = _chord_root(dax, day, wx, wy, ra + e, g, span)
        if s_lo < 0.0:  # free on [a, b]
            if b >= end:
                return end if certain else np.inf
            a, pax, pay = b, pbx, pby
            b = min(end, a + 2.0 * span)
            pbx, pby = _point(x, y, ch, sh, v, w, dt, ts, b)
            continue
        s_hi = _chord_root(dax, day, wx, wy, ra - e, g, span)
        lo = a + s_lo
        if s_hi >= 0.0:  # a contact in [a + s_lo, a + s_hi]
            hi = a + s_hi
            if hi - lo <= tol:
                return lo
            certain = True
            end = hi
            b = hi
            pbx, pby = _point(x, y, ch, sh, v, w, dt, ts, b)
        else:  # a graze within the chord's error: closer, and a shorter chord
            b = lo + 0.5 * (b - lo)
            if b - lo <= tol:
                return lo
            pbx, pby = _point(x, y, ch, sh, v, w, dt, ts, b)
        if s_lo > 0.0:
            a = lo
            pax, pay = _point(x, y, ch, sh, v, w, dt, ts, a)
    return a


@njit(cache=True, nogil=True)
def _contact(x: float, y: float, ch: float, sh: float, v: float, w: float, dt: float,
             ts: float, tk: Any, px: Any, py: Any, m: int, k2: float, mv: Any, tol: float,
             cap: float, tg: float) -> tuple[float, float]:  # pragma: no cover - compiled
    """A trajectory against every mover: its first contact and its least gap.

    The trajectory is :func:`_point`'s, sampled at the knots ``tk[:m + 1]`` (``tk[0] =
    0``) at ``px, py``, with ``|p''| <= k2``; ``mv`` rows as :func:`prepare_movers`'s.
    A disc grows until ``tg`` seconds and keeps that radius after (``inf``: it grows
    throughout); ``tg`` should be a knot (a chord across it grows throughout: a
    contact found there is never late).
    Returns ``(t, gap)``: the first contact within ``tk[m]`` (``inf``: none), exact to
    ``tol``, and the least gap over the trajectory capped at ``cap`` (0 with a contact;
    pass ``cap = 0`` when it is not wanted), the chords' (within their error ``k2
    span^2 / 8``).

    The true gap on a chord ``[t_a, t_b]`` is at least ``(f_a + f_b - L span) / 2``
    (``L = |v| + |u| + g`` bounds its rate; ``f`` the gaps at the knots), and before
    ``f_0 / L`` it is positive: the contacts are looked for first, closer only where
    that bound is not positive, then (without a contact) the gap, closer only where
    the bound is below the least gap so far. A disc that the robot is already in
    blocks only motions that close in on its centre: contact at 0 if the candidate
    closes in, else it is ignored (its gap is 0).
    """
    best = np.inf
    gap = cap
    vx0 = v * ch
    vy0 = v * sh
    av = abs(v)
    step = tk[1]  # the knots are uniform
    k = mv.shape[0]
    t_frozen = tg - 1e-9 * step  # chords from here on keep the radius of tg
    for sweep in range(2):
        if sweep == 1 and (best < np.inf or gap <= 0.0):
            break
        for i in range(k):
            qx = mv[i, 0]
            qy = mv[i, 1]
            ux = mv[i, 2]
            uy = mv[i, 3]
            r = mv[i, 4]
            g = mv[i, 5]
            dax = px[0] - qx
            day = py[0] - qy
            fa = math.sqrt(dax * dax + day * day) - r
            if fa <= 0.0:
                if sweep == 0 and dax * (vx0 - ux) + day * (vy0 - uy) < 0.0:
                    return 0.0, 0.0
                gap = 0.0
                continue
            # the gap's rate bound: the speeds, and the growth while the disc grows
            lip = av + mv[i, 6] + (g if tg > 0.0 else 0.0)
            if sweep == 0:
                gap = min(gap, fa)  # the gap at the start is a knot's too
            # no contact (sweep 0), no gap below the least so far (1) before t0
            thr = 0.0 if sweep == 0 else gap
            j0 = max(min(int((fa - thr) / (lip * step)), m), 0) if lip > 0.0 else m
            if j0 > 0:
                ta = tk[j0]
                dax = px[j0] - qx - ux * ta
                day = py[j0] - qy - uy * ta
                fa = math.sqrt(dax * dax + day * day) - r - g * min(ta, tg)
            if sweep == 0:
                gap = min(gap, fa)
            for j in range(j0, m):
                ta = tk[j]
                if ta >= best:
                    break
                tb = tk[j + 1]
                span = tb - ta
                # the radius on this chord: rj + gj t
                if ta >= t_frozen:
                    gj = 0.0
                    rj = r + g * tg
                else:
                    gj = g
                    rj = r
                dbx = px[j + 1] - qx - ux * tb
                dby = py[j + 1] - qy - uy * tb
                fb = math.sqrt(dbx * dbx + dby * dby) - r - g * min(tb, tg)
                if sweep == 0:
                    gap = min(gap, fb)  # an upper bound on the gap, for the second sweep
                if fa + fb - (lip if gj > 0.0 else av + mv[i, 6]) * span < 2.0 * thr:
                    wx = (dbx - dax) / span
                    wy = (dby - day) / span
                    ra = rj + gj * ta
                    if sweep == 0:
                        e = 0.125 * k2 * span * span
                        s = _chord_root(dax, day, wx, wy, ra + e, gj, span)
                        if s >= 0.0:
                            t = _resolve(x, y, ch, sh, v, w, dt, ts, qx, qy, ux, uy, rj, gj,
                                         k2, ta + s, tb, px[j + 1], py[j + 1], tol)
                            if t < np.inf:
                                best = min(best, t)
                                break
                    else:
                        fm = _chord_min(dax, day, wx, wy, ra, gj, span)
                        if fm < gap:
                            gap = max(fm, 0.0)
                            thr = gap
                dax = dbx
                day = dby
                fa = fb
    if best < np.inf:
        return best, 0.0
    return best, max(gap, 0.0)


@njit(cache=True, nogil=True)
def _motion(cands: Any, c: int, holonomic: bool, cs: float,
            sn: float) -> tuple[float, float, float, float]:  # pragma: no cover - compiled
    """Candidate ``c`` as ``(v, w, ch, sh)``: signed speed, turn rate, heading's cos, sin.

    A holonomic robot's centre moves straight along its velocity (its turn rate only
    turns the scanner).
    """
    if holonomic:
        vx = cands[c, 0]
        vy = cands[c, 1]
        sp = math.sqrt(vx * vx + vy * vy)
        if sp > 0.0:
            return sp, 0.0, vx / sp, vy / sp
        return 0.0, 0.0, cs, sn
    return cands[c, 0], cands[c, 1], cs, sn


@njit(cache=True, nogil=True)
def prepare_movers(x: float, y: float, xy: Any, vel: Any, radius: Any, growth: Any,
                   lag: float, clearance: float, s_max: float, horizon: float,
                   cap: float) -> Any:  # pragma: no cover - compiled
    """The moving obstacles that can matter this step, nearest first: ``(k, 8)`` rows.

    Each row is ``qx, qy, ux, uy, r, g, speed, index`` (:data:`MOVER_COLUMNS`): the
    centre ``lag`` seconds after the prediction's time, velocity, the combined radius
    (the obstacle's, grown over the lag, plus the robot's ``clearance``), the growth,
    the speed and the obstacle's index in the prediction. An obstacle is dropped when
    no motion from ``(x, y)`` at up to ``s_max`` m/s can come within ``cap`` of it
    within ``horizon``: the least of ``|D - t u| - r - cap - (g + s_max) t`` is positive
    (a convex function of ``t``: :func:`_chord_min`).
    """
    k = xy.shape[0]
    rows = np.empty((k, 8))
    key = np.empty(k)
    n = 0
    up = max(lag, 0.0)
    for i in range(k):
        qx = xy[i, 0] + lag * vel[i, 0]
        qy = xy[i, 1] + lag * vel[i, 1]
        r = radius[i] + growth[i] * up + clearance
        g = growth[i]
        dx = x - qx
        dy = y - qy
        if _chord_min(dx, dy, -vel[i, 0], -vel[i, 1], r + cap, g + s_max, horizon) > 0.0:
            continue
        rows[n, 0] = qx
        rows[n, 1] = qy
        rows[n, 2] = vel[i, 0]
        rows[n, 3] = vel[i, 1]
        rows[n, 4] = r
        rows[n, 5] = g
        rows[n, 6] = math.sqrt(vel[i, 0] ** 2 + vel[i, 1] ** 2)
        rows[n, 7] = i
        key[n] = math.sqrt(dx * dx + dy * dy) - r
        n += 1
    order = np.argsort(key[:n])
    return rows[:n][order]


@njit(cache=True, nogil=True)
def moving_curves(cands: Any, holonomic: bool, x: float, y: float, th: float,
                  horizon: float, mv: Any, cap: float, tol: float, tg: float = math.inf,
                  stand: float = -1.0) -> Any:  # pragma: no cover - compiled
    """Every candidate's held curve against the movers: ``(n, 2)`` of ``(t, gap)``.

    ``t`` is the first contact within ``horizon`` seconds (``inf``: none), exact to
    ``tol``; ``gap`` the least space-time gap over the curve, capped at ``cap`` (0 with
    a contact). The curve is sampled at :data:`_KNOTS` + 1 knots, by rotation (one
    sine and cosine per candidate), and bounded by ``|p''| = |v omega|``. The discs
    grow until ``tg`` seconds (rounded up to a knot) and keep that radius after. With
    ``stand >= 0`` the curve goes on beyond the horizon standing still at its end, for
    ever, against the discs grown for ``stand`` seconds, and ``gap`` is that extended
    trajectory's: also at most the end point's least gap to each disc's line from the
    horizon on, negative (down to ``-cap``) when the end point is that deep in a
    person's way: a curve that ends there scores below one that only touches a person
    late, even when the person reaches it after the horizon (slowing down in someone's
    way is no way out).
    """
    n = cands.shape[0]
    out = np.empty((n, 2))
    if mv.shape[0] == 0:
        for c in range(n):
            out[c, 0] = np.inf
            out[c, 1] = cap
        return out
    m = _KNOTS
    tk = np.empty(m + 1)
    for j in range(m + 1):
        tk[j] = horizon * j / m
    tge = math.inf
    if tg < horizon:
        tge = tk[min(max(math.ceil(tg * m / horizon - 1e-9), 0), m)]
    px = np.empty(m + 1)
    py = np.empty(m + 1)
    cs = math.cos(th)
    sn = math.sin(th)
    for c in range(n):
        v, w, ch, sh = _motion(cands, c, holonomic, cs, sn)
        # knots: the chord v t sinc(a) at h + a, a = w t / 2, turned on by d per knot
        d = 0.5 * w * horizon / m
        cd = math.cos(d)
        sd = math.sin(d)
        ca = 1.0
        sa = 0.0
        px[0] = x
        py[0] = y
        for j in range(1, m + 1):
            ca, sa = ca * cd - sa * sd, sa * cd + ca * sd
            a = j * d
            ln = v * tk[j] * (sa / a if a != 0.0 else 1.0)
            px[j] = x + ln * (ch * ca - sh * sa)
            py[j] = y + ln * (sh * ca + ch * sa)
        t, gap = _contact(x, y, ch, sh, v, w, np.inf, 0.0, tk, px, py, m, abs(v * w), mv,
                          tol, cap, tge)
        if stand >= 0.0:
            ex = px[m]
            ey = py[m]
            for i in range(mv.shape[0]):
                f = _chord_min(ex - mv[i, 0] - mv[i, 2] * horizon,
                               ey - mv[i, 1] - mv[i, 3] * horizon, -mv[i, 2], -mv[i, 3],
                               mv[i, 4] + mv[i, 5] * stand, 0.0, 1e9)
                gap = min(gap, max(f, -cap))
        out[c, 0] = t
        out[c, 1] = gap
    return out


@njit(cache=True, nogil=True)
def moving_margins(mvr: Any, horizon: float, cap: float) -> Any:  # pragma: no cover
    """The moving critic's input per candidate, from :func:`moving_curves`' ``(t, gap)``.

    The gap where the held curve touches no disc, else ``-cap (1 - t / horizon)``: a
    contact at ``t`` (negative, the more so the sooner), or the gap if that is lower
    (the standing extension's, negative in a person's way).
    """
    n = mvr.shape[0]
    out = np.empty(n)
    for c in range(n):
        t = mvr[c, 0]
        g = mvr[c, 1]
        out[c] = g if t == np.inf else min(g, -cap * (1.0 - min(t, horizon) / horizon))
    return out


@njit(cache=True, nogil=True)
def brake_contact(cands: Any, c: int, holonomic: bool, x: float, y: float, th: float,
                  dt: float, horizon: float, max_accel: float, max_alpha: float, mv: Any,
                  tol: float, whole: bool) -> float:  # pragma: no cover - compiled
    """The first contact of candidate ``c`` held for ``dt`` then braked to a stop.

    Braking as :func:`score_window` has it (speed and turn rate to 0 together in
    ``ts = max(|v| / max_accel, |omega| / max_alpha)``, on the same curve). Looked for
    until the stop ``t_s = dt + ts`` (or ``horizon``, if sooner) against the growing
    discs; with ``whole``, also from the stop until ``horizon``, the robot standing
    still, against the discs on their predicted lines with the radius they had grown
    to at the stop (passive safety: while the robot moves, a person may turn as the
    prediction's growth allows; once it stands, only a person who keeps walking on
    their line runs into it). ``inf``: none.
    """
    if mv.shape[0] == 0:
        return np.inf
    cs = math.cos(th)
    sn = math.sin(th)
    v, w, ch, sh = _motion(cands, c, holonomic, cs, sn)
    av = abs(v)
    ts = max(av / max_accel, abs(w) / max_alpha)
    t_end = min(dt + ts, horizon)
    best = np.inf
    if t_end > 0.0:
        tk, px, py, m = _knots(x, y, ch, sh, v, w, dt, ts, t_end, horizon)
        k2 = av * abs(w) + (av / ts if ts > 0.0 else 0.0)
        best = _contact(x, y, ch, sh, v, w, dt, ts, tk, px, py, m, k2, mv, tol, 0.0,
                        np.inf)[0]
    if best < np.inf or not whole or t_end >= horizon:
        return best
    # standing still at the stop: each disc on its line, its radius frozen there
    ex, ey = _point(x, y, ch, sh, v, w, dt, ts, t_end)
    return _standing_contact(x, y, ex, ey, v * ch, v * sh, t_end, mv, 1.0, horizon - t_end)


@njit(cache=True, nogil=True)
def _knots(x: float, y: float, ch: float, sh: float, v: float, w: float, dt: float,
           ts: float, t_end: float, horizon: float) -> Any:  # pragma: no cover - compiled
    """The curve (held ``dt``, braked in ``ts``) at ``m + 1`` knots over ``[0, t_end]``.

    Returns ``tk, px, py, m``: as many knots per second as :data:`_KNOTS` per horizon.
    """
    m = max(1, math.ceil(t_end * _KNOTS / horizon - 1e-9))
    tk = np.empty(m + 1)
    px = np.empty(m + 1)
    py = np.empty(m + 1)
    for j in range(m + 1):
        tk[j] = t_end * j / m
        px[j], py[j] = _point(x, y, ch, sh, v, w, dt, ts, tk[j])
    return tk, px, py, m


@njit(cache=True, nogil=True)
def _standing_contact(x: float, y: float, ex: float, ey: float, vx0: float, vy0: float,
                      t_end: float, mv: Any, grown: float,
                      span: float) -> float:  # pragma: no cover - compiled
    """The first time a disc on its line meets the robot standing at ``(ex, ey)``.

    The robot stands there from ``t_end`` for ``span`` seconds; each disc of ``mv`` keeps
    its velocity, with the radius it had grown to at ``t_end`` (``grown`` 1) or its
    nominal one (``grown`` 0). A disc the robot is already in at the start, ``(x, y)``
    moving at ``(vx0, vy0)``, and not closing in on, is skipped (as :func:`_contact`
    has it). ``inf``: none.
    """
    best = np.inf
    for i in range(mv.shape[0]):
        qx = mv[i, 0]
        qy = mv[i, 1]
        ux = mv[i, 2]
        uy = mv[i, 3]
        r = mv[i, 4]
        dx0 = x - qx
        dy0 = y - qy
        if math.sqrt(dx0 * dx0 + dy0 * dy0) <= r and dx0 * (vx0 - ux) + dy0 * (vy0 - uy) >= 0.0:
            continue
        s = _chord_root(ex - qx - ux * t_end, ey - qy - uy * t_end, -ux, -uy,
                        r + grown * mv[i, 5] * t_end, 0.0, span)
        if s >= 0.0:
            best = min(best, t_end + s)
    return best


#: An escape's contact times count up to this many horizons (later ones are equal).
_ESCAPE_HORIZONS = 4.0


@njit(cache=True, nogil=True)
def escape_contact(cands: Any, c: int, holonomic: bool, x: float, y: float, th: float,
                   horizon: float, t_static: float, mv: Any,
                   tol: float) -> float:  # pragma: no cover - compiled
    """When candidate ``c``'s way out first meets a mover on its line (``inf``: never).

    The way out is the held curve until ``min(horizon, t_static)`` (``t_static``: when
    it would meet a static obstacle), then standing there for ever; the movers are the
    discs of ``mv`` without growth (each person on their predicted line). A robot in
    a person's way is met however long it waits; one that gets out of it is not.
    """
    if mv.shape[0] == 0:
        return np.inf
    cs = math.cos(th)
    sn = math.sin(th)
    v, w, ch, sh = _motion(cands, c, holonomic, cs, sn)
    t_end = min(horizon, t_static)
    best = np.inf
    if t_end > 0.0 and v != 0.0:
        tk, px, py, m = _knots(x, y, ch, sh, v, w, np.inf, 0.0, t_end, horizon)
        best = _contact(x, y, ch, sh, v, w, np.inf, 0.0, tk, px, py, m, abs(v * w), mv,
                        tol, 0.0, 0.0)[0]
    else:
        t_end = 0.0
    if best < np.inf:
        return best
    ex, ey = _point(x, y, ch, sh, v, w, np.inf, 0.0, t_end)
    return _standing_contact(x, y, ex, ey, v * ch, v * sh, t_end, mv, 0.0, 1e9)


@njit(cache=True, nogil=True)
def _argmax(a: Any, skip: Any) -> int:  # pragma: no cover - compiled
    """The first index of the largest finite-or-inf ``a`` not ``skip``ped; -1 if none > -inf."""
    best = -1
    top = -np.inf
    for c in range(a.shape[0]):
        if a[c] > top and not skip[c]:
            top = a[c]
            best = c
    return best


@njit(cache=True, nogil=True)
def select_window(cands: Any, ev: Any, sc: Any, mvr: Any, holonomic: bool, x: float,
                  y: float, th: float, dt: float, horizon: float, max_accel: float,
                  max_alpha: float, mv: Any, tol: float,
                  full: bool) -> tuple[int, int]:  # pragma: no cover - compiled
    """Admissibility in time, and the choice: ``(best, status)``.

    ``sc`` is :func:`score_window`'s (column 0 static admissibility, 5 the score, 7 the
    score without the moving critic), ``mvr`` :func:`moving_curves`' widened to 4
    columns; both are completed in place. A candidate stays admissible if, held for
    ``dt`` and braked, it touches no mover before it stops, nor standing after until the
    horizon (:func:`brake_contact` with ``whole``, written to ``mvr[:, 2]``; ``nan``
    where not looked at). The best admissible candidate is found best score first,
    ``_LAZY`` at a time (all of them with ``full``): the same choice as checking all.
    ``status``: 0 the static DWA's choice, 1 another one (it yielded to a mover), 2
    nothing admissible but some candidates admissible for the static obstacles: among
    those, the one whose escape time (``mvr[:, 3]``, :func:`escape_contact`: its held
    curve until the horizon or a static obstacle, then standing there, against the
    movers on their lines without growth, counted up to ``_ESCAPE_HORIZONS`` horizons)
    is longest, ties by score: a way out of every person's way first; 3 nothing
    admissible at all (``best = -1``).
    """
    n = cands.shape[0]
    for c in range(n):
        mvr[c, 2] = np.nan
        mvr[c, 3] = np.nan
    never = np.zeros(n, dtype=np.bool_)
    static_best = _argmax(sc[:, 7], never)
    if mv.shape[0] == 0:
        best = _argmax(sc[:, 5], never)
        return best, 0 if best >= 0 else 3
    raw = sc[:, 5].copy()
    out = np.zeros(n, dtype=np.bool_)  # ruled out by a mover
    best = -1
    tries = 0
    while not full and tries < _LAZY:
        c = _argmax(sc[:, 5], out)
        if c < 0:
            break
        t = brake_contact(cands, c, holonomic, x, y, th, dt, horizon, max_accel, max_alpha,
                          mv, tol, True)
        mvr[c, 2] = t
        if t == np.inf:
            best = c
            break
        out[c] = True
        sc[c, 0] = 0.0
        sc[c, 5] = -np.inf
        tries += 1
    if best < 0 and (full or tries >= _LAZY):
        for c in range(n):
            if sc[c, 0] > 0.5:
                t = brake_contact(cands, c, holonomic, x, y, th, dt, horizon, max_accel,
                                  max_alpha, mv, tol, True)
                mvr[c, 2] = t
                if t < np.inf:
                    sc[c, 0] = 0.0
                    sc[c, 5] = -np.inf
        best = _argmax(sc[:, 5], never)
    if best >= 0:
        return best, 0 if best == static_best else 1
    # nothing admissible: among the statically admissible, the latest escape (the held
    # curve until the horizon or its first static obstacle, then standing there, against
    # the discs on their lines: out of every person's way is never met), ties by score
    top = -np.inf
    top_score = -np.inf
    for c in range(n):
        if raw[c] == -np.inf:
            continue
        speed = ev[c, 5]
        t_static = ev[c, 0] / speed if speed > 0.0 else np.inf
        esc = min(escape_contact(cands, c, holonomic, x, y, th, horizon, t_static, mv, tol),
                  _ESCAPE_HORIZONS * horizon)
        mvr[c, 3] = esc
        if esc > top or (esc == top and raw[c] > top_score):
            top = esc
            top_score = raw[c]
            best = c
    return best, 2 if best >= 0 else 3


def corner_radius(radius: float, res: float) -> float:
    """The clearance (m) to keep from face corners so as to keep ``radius`` from the faces.

    ``sqrt(radius^2 + (res / 2)^2)`` for cells of side ``res`` (see
    :func:`boundary_points`).

    Examples
    --------
    >>> round(corner_radius(0.2, 0.1), 4)
    0.2062
    """
    return math.sqrt(radius * radius + 0.25 * res * res)


@njit(cache=True, nogil=True)
def boundary_points(blocked: Any, ci: int, cj: int, half: int) -> Any:  # pragma: no cover
    """The corners of the faces of blocked cells that border free space, in a square window.

    For every face of a blocked cell whose neighbour across it is free, its two corners
    in continuous cell coordinates (a corner shared by two faces in line once; a corner
    of two faces at an angle may appear twice). The map edge is a wall: the cells just
    beyond it count as blocked, so a free cell on the border has its outer face too.
    The corners stand in for the squares exactly when the clearance is grown: a disc
    whose centre keeps ``sqrt(r^2 + 1/4)`` cells from every corner keeps ``r`` from
    every face (the nearest point of a unit face to a centre that is that far from both
    its ends is at least ``r`` away), see :func:`corner_radius`.
    """
    h, w = blocked.shape
    i0 = max(ci - half, -1)
    i1 = min(ci + half, w)
    j0 = max(cj - half, -1)
    j1 = min(cj + half, h)
    cap = 8 * max(i1 - i0 + 1, 0) * max(j1 - j0 + 1, 0)
    out = np.empty((cap, 2), dtype=np.float64)
    n = 0
    for j in range(j0, j1 + 1):
        for i in range(i0, i1 + 1):
            if 0 <= i < w and 0 <= j < h and not blocked[j, i]:
                continue
            for di, dj in ((1, 0), (-1, 0), (0, 1), (0, -1)):
                ni = i + di
                nj = j + dj
                if ni < 0 or nj < 0 or ni >= w or nj >= h or blocked[nj, ni]:
                    continue
                # the face between (i, j) and its free neighbour: its first corner;
                # its second corner unless the next cell along the face has the same
                # open face (whose first corner it is)
                fx = i + 0.5 * di
                fy = j + 0.5 * dj
                tx = 0.5 * abs(dj)
                ty = 0.5 * abs(di)
                out[n, 0] = fx - tx
                out[n, 1] = fy - ty
                n += 1
                ai = i + abs(dj)
                aj = j + abs(di)
                bi = ai + di
                bj = aj + dj
                a_blocked = not (0 <= ai < w and 0 <= aj < h) or blocked[aj, ai]
                b_free = 0 <= bi < w and 0 <= bj < h and not blocked[bj, bi]
                if not (a_blocked and b_free and ai <= i1 and aj <= j1):
                    out[n, 0] = fx + tx
                    out[n, 1] = fy + ty
                    n += 1
    return out[:n]


@njit(cache=True, nogil=True)
def score_window(cands: Any, ev: Any, holonomic: bool, x: float, y: float, th: float,
                 dt: float, max_speed: float, max_accel: float, max_alpha: float,
                 objective: int, tx: float, ty: float, want: float, cap: float,
                 goal_tol: float, weights: Any, nf_end: Any, descent: Any, nf0: float,
                 nf_scale: float, gaps: Any, w_moving: float) -> Any:  # pragma: no cover
    """Admissibility and the objective for every evaluated candidate.

    ``ev`` is :func:`evaluate`'s output. ``objective`` 0 is the classic one (weights
    heading, clearance, velocity, goal; the heading is judged where the robot would
    stop, towards the target ``(tx, ty)``), 1 the global one (weights vel, nf, dnf,
    goal; ``nf_end`` and ``descent`` per candidate). ``gaps`` are the candidates' least
    space-time gaps to the moving obstacles (:func:`moving_curves`; empty: none), scored
    by :func:`~navlab.local.dwa.critics.moving_clearance` with weight ``w_moving`` as a
    shortfall, ``w_moving * (term - 1)`` (nothing when no mover comes within ``cap``).
    Returns ``(n, 8)``: admissible (1/0, for the static obstacles), the four terms, the
    weighted score (``-inf`` where inadmissible), the moving term, and the score
    without it (as the static DWA has it).
    """
    n = cands.shape[0]
    out = np.empty((n, 8), dtype=np.float64)
    moving = gaps.shape[0] > 0
    cs = math.cos(th)
    sn = math.sin(th)
    for c in range(n):
        dist = ev[c, 0]
        speed = ev[c, 5]
        if holonomic:
            w = 0.0
            v = speed
        else:
            v = cands[c, 0]
            w = cands[c, 1]
        ts = max(speed / max_accel, abs(w) / max_alpha)
        stop = 0.5 * speed * ts
        ok = speed == 0.0 or speed * dt + stop <= dist
        if objective == 0:
            # where the robot stops if it holds this for dt, then brakes on the curve,
            # and its direction of motion there (a unit vector)
            s = min(speed * dt + stop, dist)
            if holonomic:
                if speed > 0.0:
                    hux = cands[c, 0] / speed
                    huy = cands[c, 1] / speed
                    hx = x + hux * s
                    hy = y + huy * s
                else:
                    hx, hy, hux, huy = x, y, cs, sn
            else:
                tau = s / speed if speed > 0.0 else dt
                if abs(w) > 1e-9:
                    hth = th + w * tau
                    sa = math.sin(hth)
                    ca = math.cos(hth)
                    rr = v / w
                    hx = x + rr * (sa - sn)
                    hy = y - rr * (ca - cs)
                else:
                    sa, ca = sn, cs
                    hx = x + v * tau * cs
                    hy = y + v * tau * sn
                hux, huy = (-ca, -sa) if v < 0.0 else (ca, sa)
            # clearance along at most half a turn (a circle that never meets anything
            # only brings the robot back)
            dc = dist
            if abs(w) > 1e-9 and speed > 0.0:
                dc = min(dc, math.pi * speed / abs(w))
            t1 = critics.heading_along(hx, hy, hux, huy, tx, ty)
            t2 = critics.clearance(dc, cap)
            t3 = critics.velocity(speed, max_speed, want)
            t4 = critics.goal_reached(ev[c, 4], goal_tol)
        else:
            # the direction of motion at the end of the horizon
            if holonomic:
                end_dir = math.atan2(cands[c, 1], cands[c, 0]) if speed > 0.0 else th
            else:
                end_dir = ev[c, 3] + (math.pi if v < 0.0 else 0.0)
            t1 = critics.velocity(speed, max_speed, want)
            t2 = critics.nf_alignment(end_dir, descent[c])
            t3 = critics.nf_progress(nf0, nf_end[c], nf_scale)
            t4 = critics.goal_reached(ev[c, 4], goal_tol)
        t5 = critics.moving_clearance(gaps[c], cap) if moving else 1.0
        out[c, 0] = 1.0 if ok else 0.0
        out[c, 1] = t1
        out[c, 2] = t2
        out[c, 3] = t3
        out[c, 4] = t4
        score = weights[0] * t1 + weights[1] * t2 + weights[2] * t3 + weights[3] * t4
        out[c, 7] = score if ok else -np.inf
        if moving:
            score += w_moving * (t5 - 1.0)
        out[c, 5] = score if ok else -np.inf
        out[c, 6] = t5
    return out


@njit(cache=True, nogil=True)
def evaluate_scored(cands: Any, holonomic: bool, x: float, y: float, th: float, horizon: float,
                    ox: Any, oy: Any, re: float, cap: float, gx: float, gy: float,
                    goal_tol: float, dt: float, max_speed: float, max_accel: float,
                    max_alpha: float, tx: float, ty: float, want: float, weights: Any,
                    nf_scale: float, mv: Any, w_moving: float, tol: float,
                    full: bool, tg: float = math.inf,
                    stand: float = -1.0) -> Any:  # pragma: no cover - compiled
    """The classic objective's whole step in one compiled call.

    :func:`evaluate` (the static obstacles), :func:`moving_curves` (the movers ``mv``,
    rows of :func:`prepare_movers`), :func:`score_window`, :func:`select_window`.
    Returns ``(ev, sc, mvr, best, status)``: the arrays of those functions (``mvr``
    ``(n, 4)``) and :func:`select_window`'s answer; with no movers ``best`` is the index
    of the highest score (the first of equals, as ``np.argmax``), ``-1`` when no
    candidate is admissible, as the static DWA has it.
    """
    ev = evaluate(cands, holonomic, x, y, th, horizon, ox, oy, re, cap, gx, gy, goal_tol)
    mvr = np.empty((cands.shape[0], 4))
    mvr[:, :2] = moving_curves(cands, holonomic, x, y, th, horizon, mv, cap, tol, tg, stand)
    empty = np.zeros(0)
    gaps = moving_margins(mvr, horizon, cap) if mv.shape[0] > 0 else empty
    sc = score_window(cands, ev, holonomic, x, y, th, dt, max_speed, max_accel, max_alpha, 0,
                      tx, ty, want, cap, goal_tol, weights, empty, empty, 0.0, nf_scale, gaps,
                      w_moving)
    best, status = select_window(cands, ev, sc, mvr, holonomic, x, y, th, dt, horizon,
                                 max_accel, max_alpha, mv, tol, full)
    return ev, sc, mvr, best, status


@njit(cache=True, nogil=True)
def face_points_m(blocked: Any, ci: int, cj: int, half: int, ox: float, oy: float,
                  res: float) -> Any:  # pragma: no cover - compiled
    """:func:`boundary_points` in metres: two arrays ``x, y``.

    ``ox, oy`` is the map's lower-left corner, ``res`` its resolution; row 0 is its top.
    """
    faces = boundary_points(blocked, ci, cj, half)
    m = faces.shape[0]
    h = blocked.shape[0]
    xs = np.empty(m)
    ys = np.empty(m)
    for k in range(m):
        xs[k] = ox + (faces[k, 0] + 0.5) * res
        ys[k] = oy + (h - faces[k, 1] - 0.5) * res
    return xs, ys


@njit(cache=True, nogil=True)
def window_grid(v_lo: float, v_hi: float, w_lo: float, w_hi: float, nv: int, nw: int,
                bv: float, bw: float) -> Any:  # pragma: no cover - compiled
    """The window's ``nv x nw`` velocities, then the braking command: rows ``(v, w, 0)``.

    The grid includes the window's corners, and ``omega = 0`` when the window holds it.
    """
    add_zero = w_lo < 0.0 < w_hi
    ws = np.empty(nw + 1, dtype=np.float64)
    m = 0
    for k in range(nw):
        ws[m] = w_lo + (w_hi - w_lo) * k / (nw - 1) if nw > 1 else 0.0
        if ws[m] == 0.0:
            add_zero = False
        m += 1
    if add_zero:
        ws[m] = 0.0
        m += 1
        ws[:m].sort()
    out = np.zeros((nv * m + 1, 3), dtype=np.float64)
    r = 0
    for i in range(nv):
        v = v_lo + (v_hi - v_lo) * i / (nv - 1) if nv > 1 else v_hi
        for k in range(m):
            out[r, 0] = v
            out[r, 1] = ws[k]
            r += 1
    out[r, 0] = bv
    out[r, 1] = bw
    return out
