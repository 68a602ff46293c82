"""The DWA against moving obstacles: the space-time kernels against dense sampling of the
curves and the discs, the choice against a crossing disc checked by sampling, the
closed loop on the built-in scenarios with people, and the report's counts."""

from __future__ import annotations

import math

import numpy as np
import pytest

from navlab.local import make
from navlab.local.dwa import critics
from navlab.local.dwa._kernels import (
    brake_contact,
    escape_contact,
    moving_curves,
    moving_margins,
    prepare_movers,
)
from navlab.local.dwa.window import candidates
from navlab.perception.prediction import Moving
from navlab.robot.model import RobotSpec, State
from navlab.sim import load_scenario, simulate

from ._scans import observation

ROBOT = RobotSpec(radius=0.2, max_speed=0.6, max_omega=1.5, max_accel=0.8, max_alpha=3.0)
H = 3.0
DT = 0.1


# ------------------------------------------------------------------ references
def held_time(t: np.ndarray, dt: float, ts: float) -> np.ndarray:
    """How far along the held curve (in held seconds) the robot is at ``t``: held for
    ``dt``, then its speed falls linearly to 0 in ``ts`` (``dt = inf``: held)."""
    t = np.asarray(t, dtype=np.float64)
    if not math.isfinite(dt):
        return t
    s = np.clip(t - dt, 0.0, ts)
    tau = np.minimum(t, dt) + s - (0.5 * s * s / ts if ts > 0 else 0.0)
    return tau


def arc_points(x: float, y: float, th: float, v: float, w: float,
               tau: np.ndarray) -> np.ndarray:
    """The centre after ``tau`` held seconds of ``(v, w)`` from ``(x, y, th)``: the
    circle's closed form (a line when ``w == 0``)."""
    if abs(w) < 1e-12:
        return np.column_stack([x + v * tau * math.cos(th), y + v * tau * math.sin(th)])
    r = v / w
    a = th + w * tau
    return np.column_stack([x + r * (np.sin(a) - math.sin(th)),
                            y - r * (np.cos(a) - math.cos(th))])


def disc_gap(p: np.ndarray, t: np.ndarray, row: np.ndarray, tg: float = math.inf) -> np.ndarray:
    """``|p(t) - q(t)| - radius(t)`` against one prepared mover row (growth until ``tg``)."""
    q = row[:2] + t[:, None] * row[2:4]
    return np.hypot(*(p - q).T) - row[4] - row[5] * np.minimum(t, tg)


def first_sampled(gap: np.ndarray, t: np.ndarray) -> float:
    hit = np.flatnonzero(gap <= 0.0)
    return float(t[hit[0]]) if len(hit) else math.inf


def random_movers(rng: np.random.Generator, x: float, y: float, k: int) -> np.ndarray:
    """``k`` discs near the robot, none over it, as prepare_movers keeps them."""
    xy: list[np.ndarray] = []
    vel: list[tuple[float, float]] = []
    rad: list[float] = []
    gr: list[float] = []
    while len(xy) < k:
        p = rng.uniform(-3.0, 3.0, 2) + np.array([x, y])
        r = rng.uniform(0.2, 0.35)
        if math.hypot(p[0] - x, p[1] - y) < r + 0.3 + 0.05:
            continue
        sp, a = rng.uniform(0.0, 0.6), rng.uniform(-math.pi, math.pi)
        xy.append(p)
        vel.append((sp * math.cos(a), sp * math.sin(a)))
        rad.append(r)
        gr.append(rng.choice([0.0, rng.uniform(0.0, 0.3)]))
    return prepare_movers(x, y, np.array(xy), np.array(vel), np.array(rad), np.array(gr),
                          0.0, 0.28, 0.6, H, 1.5)


# ------------------------------------------------------------------ kernels
@pytest.mark.parametrize("tg", [math.inf, 0.0, 0.5])
def test_moving_curves_first_contact_and_gap_against_dense_sampling(tg):
    rng = np.random.default_rng(7)
    tt = np.linspace(0.0, H, 30001)
    step = tt[1]
    checked = hits = 0
    for _ in range(40):
        st = State(5.0, 5.0, rng.uniform(-math.pi, math.pi), v=rng.uniform(0, 0.6),
                   omega=rng.uniform(-1.5, 1.5))
        mv = random_movers(rng, st.x, st.y, int(rng.integers(1, 4)))
        if len(mv) == 0:
            continue
        cands = candidates(ROBOT, st, DT, 4, 5)
        out = moving_curves(cands, False, st.x, st.y, st.theta, H, mv, 1.5, 1e-7, tg, -1.0)
        # the kernel rounds tg up to a knot of the horizon's twelve
        tge = H * math.ceil(tg * 12 / H - 1e-9) / 12 if tg < H else math.inf
        for c, (v, w, _) in enumerate(cands):
            p = arc_points(st.x, st.y, st.theta, v, w, tt)
            gaps = np.array([disc_gap(p, tt, row, tge) for row in mv])
            t_ref = first_sampled(gaps.min(axis=0), tt)
            t_k, gap_k = out[c]
            checked += 1
            if t_ref < math.inf:
                hits += 1
                # never later than the truth, and no earlier than the sample before it
                assert t_ref - step - 1e-6 <= t_k <= t_ref + 1e-6, (c, t_k, t_ref)
                assert gap_k == 0.0
            elif t_k < math.inf:
                # a graze between two samples: the gap there is (nearly) nil
                k = round(t_k / step)
                assert gaps[:, max(k - 2, 0):k + 3].min() < 1e-3, (c, t_k)
            else:
                # no contact: the least gap, to the chords' error |v w| (H / 12)^2 / 8
                want = min(float(gaps.min()), 1.5)
                err = abs(v * w) * (H / 12) ** 2 / 8 + 1e-6
                assert want - err - 1e-4 <= gap_k <= want + err + 1e-4, (c, gap_k, want)
    assert checked > 500 and hits > 50


def test_the_standing_extension_is_the_end_points_least_gap_to_each_line():
    rng = np.random.default_rng(3)
    far = np.linspace(H, H + 200.0, 200001)
    inside = 0
    for _ in range(20):
        st = State(5.0, 5.0, rng.uniform(-math.pi, math.pi), v=rng.uniform(0, 0.6))
        mv = random_movers(rng, st.x, st.y, 2)
        cands = candidates(ROBOT, st, DT, 3, 4)
        plain = moving_curves(cands, False, st.x, st.y, st.theta, H, mv, 1.5, 1e-7, 0.0, -1.0)
        stand = moving_curves(cands, False, st.x, st.y, st.theta, H, mv, 1.5, 1e-7, 0.0, 0.5)
        for c, (v, w, _) in enumerate(cands):
            assert stand[c, 0] == plain[c, 0]          # the contact is the held curve's
            end = arc_points(st.x, st.y, st.theta, v, w, np.array([H]))
            rest = min(float(np.min(np.hypot(*(end - row[:2] - far[:, None] * row[2:4]).T)
                                    - row[4] - 0.5 * row[5])) for row in mv)
            # negative in a person's way: how deep, down to -cap
            want = min(plain[c, 1], max(rest, -1.5))
            assert stand[c, 1] == pytest.approx(want, abs=2e-3)
            inside += rest < 0.0
    assert inside > 5


def braked_reference(st: State, v: float, w: float, row_set: np.ndarray,
                     whole: bool) -> float:
    """First sampled contact of the held-then-braked trajectory: growing discs until the
    stop, then (``whole``) standing until the horizon against the discs frozen there."""
    ts = max(abs(v) / ROBOT.max_accel, abs(w) / ROBOT.max_alpha)
    t_stop = min(DT + ts, H)
    tt = np.linspace(0.0, t_stop, 20001)
    p = arc_points(st.x, st.y, st.theta, v, w, held_time(tt, DT, ts))
    best = math.inf
    for row in row_set:
        best = min(best, first_sampled(disc_gap(p, tt, row), tt))
    if whole and best == math.inf and t_stop < H:
        t2 = np.linspace(t_stop, H, 20001)
        for row in row_set:
            g = disc_gap(np.repeat(p[-1:], len(t2), axis=0), t2, row, tg=t_stop)
            best = min(best, first_sampled(g, t2))
    return best


def test_brake_contact_against_dense_sampling():
    rng = np.random.default_rng(11)
    hits = 0
    for _ in range(40):
        st = State(5.0, 5.0, rng.uniform(-math.pi, math.pi), v=rng.uniform(0, 0.6),
                   omega=rng.uniform(-1.5, 1.5))
        mv = random_movers(rng, st.x, st.y, 2)
        if len(mv) == 0:
            continue
        cands = candidates(ROBOT, st, DT, 3, 4)
        for c in range(len(cands)):
            v, w = cands[c, :2]
            for whole in (False, True):
                t_k = brake_contact(cands, c, False, st.x, st.y, st.theta, DT, H,
                                    ROBOT.max_accel, ROBOT.max_alpha, mv, 1e-7, whole)
                t_ref = braked_reference(st, v, w, mv, whole)
                if t_ref == math.inf:
                    assert t_k == math.inf or t_k > H - 1e-3 or np.isclose(t_k, t_ref), t_k
                    continue
                hits += 1
                assert t_ref - 2e-3 <= t_k <= t_ref + 1e-6, (c, whole, t_k, t_ref)
    assert hits > 15


def test_escape_contact_is_the_way_out_met_on_the_nominal_lines():
    rng = np.random.default_rng(5)
    hits = nevers = 0
    for _ in range(30):
        st = State(5.0, 5.0, rng.uniform(-math.pi, math.pi), v=rng.uniform(0, 0.6))
        mv = random_movers(rng, st.x, st.y, 2)
        cands = candidates(ROBOT, st, DT, 3, 3)
        for c in range(len(cands)):
            v, w = cands[c, :2]
            t_static = rng.choice([math.inf, rng.uniform(0.2, H)])
            t_k = escape_contact(cands, c, False, st.x, st.y, st.theta, H, t_static, mv, 1e-7)
            t1 = min(H, t_static) if v != 0 else 0.0
            tt = np.linspace(0.0, t1, 6001)
            p = arc_points(st.x, st.y, st.theta, v, w, tt)
            t2 = np.linspace(t1, t1 + 100.0, 100001)
            ref = math.inf
            for row in mv:
                nominal = row.copy()
                nominal[5] = 0.0
                ref = min(ref, first_sampled(disc_gap(p, tt, nominal), tt),
                          first_sampled(disc_gap(np.repeat(p[-1:], len(t2), 0), t2, nominal),
                                        t2))
            if ref == math.inf:
                nevers += 1
                assert t_k == math.inf or t_k > t1 + 99.0
            else:
                hits += 1
                assert ref - 2e-3 <= t_k <= ref + 1e-6, (t_k, ref)
    assert hits > 10 and nevers > 10


def test_the_moving_margin_counts_the_time_to_contact():
    mvr = np.array([[math.inf, 0.7], [1.5, 0.0], [0.0, 0.0], [3.0, 0.0], [2.7, -0.6]])
    m = moving_margins(mvr, 3.0, 1.5)
    # a late contact whose end stands deep in a person's way counts the depth
    assert m.tolist() == pytest.approx([0.7, -0.75, -1.5, 0.0, -0.6])
    m = m[:4]
    terms = [critics.moving_clearance(g, 1.5) for g in m]
    # a gap beats a contact at the horizon, which beats a sooner one
    assert terms[0] > terms[3] > terms[1] > terms[2] == -1.0


# ------------------------------------------------------------------ the choice
def crossing_obs(rng: np.random.Generator, objective: str):
    """A robot driving along y = 5 and a person about to cross its way from the side."""
    v0 = rng.uniform(0.3, 0.6)
    st = State(2.0, 5.0, 0.0, v=v0)
    side = rng.choice([-1.0, 1.0])
    px = 2.0 + rng.uniform(0.6, 1.6)
    sp = rng.uniform(0.3, 0.5)
    py = 5.0 - side * rng.uniform(0.8, 1.6)
    moving = Moving(0.0, np.array([1]), np.array([[px, py]]), np.array([[0.0, side * sp]]),
                    np.array([0.3]), np.array([rng.uniform(0.0, 0.2)]))
    obs = observation(np.zeros((0, 2)), st, goal=(9.0, 5.0))
    obs = obs._replace(moving=moving)
    dwa = make("dwa", ROBOT, {"objective": objective})
    dwa.reset((9.0, 5.0), st)
    return dwa, obs


@pytest.mark.parametrize("objective", ["classic", "global"])
def test_a_crossing_disc_the_chosen_commands_braked_trajectory_never_meets(objective):
    rng = np.random.default_rng(2)
    changed = 0
    for _ in range(25):
        dwa, obs = crossing_obs(rng, objective)
        ev = dwa.evaluate(obs)
        mv = ev["movers"]
        assert len(mv) == 1
        cands = ev["candidates"]
        # the DWA without the person: the same window
        blind = dwa.evaluate(obs._replace(moving=Moving.empty()))
        assert np.array_equal(blind["candidates"], cands)
        static_best = blind["best"]
        k = ev["best"]
        assert k >= 0
        st = obs.state
        v, w = cands[k, :2]
        t_ref = braked_reference(st, v, w, mv, whole=True)
        if ev["status"] in (0, 1):
            assert t_ref == math.inf, (ev["status"], cands[k], t_ref)
        # where the straight-on choice would be walked into, it brakes or swerves
        sv, sw = cands[static_best, :2]
        if braked_reference(st, sv, sw, mv, whole=True) < math.inf:
            changed += 1
            assert (v, w) != (sv, sw)
        cmd = dwa.step(obs)
        assert (cmd.v, cmd.omega) == (v, w)
    assert changed >= 5


# ------------------------------------------------------------------ closed loop
@pytest.mark.parametrize("scenario,objective,seed", [
    ("head-on", "classic", 0), ("head-on", "global", 1), ("head-on", "classic", 2),
    ("crossing-timed", "global", 0), ("doorway", "classic", 0), ("overtake", "classic", 1),
])
def test_the_built_in_scenarios_with_people_are_passed(scenario, objective, seed):
    base = load_scenario(scenario)
    run = simulate(base.with_overrides(controller="dwa",
                                       controller_params={**base.controller_params,
                                                          "objective": objective}), seed=seed)
    assert run.collisions == 0, (run.reason, run.events[-3:])
    assert run.success, (run.reason, run.events[-3:])
    assert run.min_gap_moving_m > 0.0
    rep = run.controller_report
    assert rep["moving_obstacles_considered"] >= 1 and rep["steps_with_moving"] > 0


def test_head_on_with_the_oracle_passes():
    scen = load_scenario("head-on").with_overrides(prediction="oracle")
    run = simulate(scen, seed=0)
    assert run.success and run.collisions == 0, (run.reason, run.events[-3:])


def test_the_report_counts_the_steps_as_recorded():
    base = load_scenario("crossing-timed")
    run = simulate(base, seed=0, record=True)
    rep = run.controller_report
    dbg = [d for d in run.debug if d is not None]
    assert len(dbg) == run.steps
    with_moving = sum(d["moving_considered"] > 0 for d in dbg)
    assert rep["steps_with_moving"] == with_moving > 0
    assert rep["steps_yielding"] == sum(d["moving_status"] == "yielded" for d in dbg)
    assert rep["steps_escaping"] == sum(d["moving_status"] == "escape" for d in dbg)
    assert rep["steps_yielding"] > 0
    assert rep["moving_obstacles_considered"] >= 1
    # predicting nothing: nothing counted
    quiet = simulate(base.with_overrides(prediction="none"), seed=0).controller_report
    assert quiet["steps_with_moving"] == quiet["steps_yielding"] == 0
    assert quiet["moving_obstacles_considered"] == quiet["steps_escaping"] == 0
