"""The moving-obstacle tracker (navlab.perception.tracking) against the simulator's truth.

Every case builds an 8 x 8 m room (0.1 m cells, walls on its border), a
:class:`~navlab.sim.world.World` with the obstacles of the case, and scans it at 10 Hz
with a 360-beam :class:`~navlab.sim.sensor.RangeScanner`. The errors are measured
against the discs' true centres and velocities (``MovingDisc.position`` and
``MovingDisc.pieces``).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from navlab.core.errors import InvalidOption
from navlab.core.grid import GridMap
from navlab.geometry.frame import Frame
from navlab.perception import Tracker as ExportedTracker
from navlab.perception.tracking import DEFAULTS, Track, Tracker
from navlab.robot.scan import Scan
from navlab.sim.sensor import RangeScanner
from navlab.sim.world import MovingDisc, Shape, World, rasterize

RES = 0.1
DT = 0.1


def room(n: int = 80) -> np.ndarray:
    occ = np.zeros((n, n), bool)
    occ[0, :] = occ[-1, :] = occ[:, 0] = occ[:, -1] = True
    return occ


def grid_of(occ: np.ndarray) -> GridMap:
    return GridMap.from_occupancy(occ, resolution=RES)


def run(world: World, known: GridMap, pose, steps: int, *, noise: float = 0.01, seed: int = 0,
        scanner: RangeScanner | None = None, **params):
    """Scan ``world`` from ``pose`` (a tuple, or a function of t) every DT; returns the
    tracker and, per scan, ``(t, confirmed tracks)``."""
    sc = scanner or RangeScanner(beams=360, max_range=8.0, noise_std=noise)
    tracker = Tracker.from_grid(known, **params)
    rng = np.random.default_rng(seed)
    history = []
    for k in range(steps):
        t = k * DT
        x, y, th = pose(t) if callable(pose) else pose
        history.append((t, tracker.update(sc.scan(world, x, y, th, t, rng), t)))
    return tracker, history


def true_velocity(disc: MovingDisc, t: float) -> np.ndarray:
    piece = disc.pieces(t, t + 1e-6)[0]
    return np.array(piece[4:6])


def nearest_ids(discs, history, reach: float = 0.5):
    """Per disc, per scan: the id of the confirmed track nearest its true centre (None
    when no confirmed track is within ``reach``)."""
    out = [[] for _ in discs]
    for t, tracks in history:
        for k, d in enumerate(discs):
            c = d.position(t)
            near = [(math.hypot(tr.x - c[0], tr.y - c[1]), tr.id) for tr in tracks]
            near = [n for n in near if n[0] < reach]
            out[k].append(min(near)[1] if near else None)
    return out


def id_switches(ids) -> tuple[int, int]:
    """``(switches, gaps)`` of one disc's sequence of track ids from its first
    confirmed track to the end: a switch is a change of id, a gap a scan without one."""
    switches = gaps = 0
    last = None
    for i in ids:
        if i is None:
            gaps += last is not None
            continue
        switches += last is not None and i != last
        last = i
    return switches, gaps


def errors(disc: MovingDisc, ids, history):
    """Position and velocity errors of the disc's matched track, scan by scan."""
    pos, vel = [], []
    for i, (t, tracks) in zip(ids, history, strict=True):
        if i is None:
            continue
        tr = next(tr for tr in tracks if tr.id == i)
        pos.append(math.hypot(tr.x - disc.position(t)[0], tr.y - disc.position(t)[1]))
        v = true_velocity(disc, t)
        vel.append(math.hypot(tr.vx - v[0], tr.vy - v[1]))
    return np.array(pos), np.array(vel)


def rms(a) -> float:
    return float(np.sqrt(np.mean(np.square(a))))


# ----------------------------------------------------------------- one disc
def test_one_disc_crossing_in_front_is_tracked_to_centimetres():
    known = grid_of(room())
    disc = MovingDisc(0.3, ((1.0, 4.0),), velocity=(0.6, 0.0))
    tracker, history = run(World(known, moving=[disc]), known, (4.0, 1.0, math.pi / 2), 100)
    (ids,) = nearest_ids([disc], history)
    first = next(k for k, i in enumerate(ids) if i is not None)
    assert first <= 3                                      # confirmed at the third scan
    assert id_switches(ids) == (0, 0)
    pos, vel = errors(disc, ids, history)
    assert rms(pos) < 0.05, rms(pos)
    assert rms(vel) < 0.1, rms(vel)
    tr = history[-1][1][0]
    assert abs(tr.radius - 0.3) < 0.03
    assert tr.confirmed and tr.hits == 100 and tr.misses == tr.unseen == 0
    assert tr.age_s == pytest.approx(9.9)
    assert tracker.stats == {"updates": 100, "births": 1, "deaths": 0, "tracks_confirmed": 1,
                             "active": 1, "confirmed": 1}
    # constant velocity ahead, the radius grown by two sigma of the position
    x, y, grown = tracker.predict(tr, 1.0)
    want = disc.position(history[-1][0] + 1.0)
    assert math.hypot(x - want[0], y - want[1]) < 0.1
    _, _, now = tracker.predict(tr, 0.0)
    sigma = math.sqrt(np.linalg.eigvalsh(tr.cov[:2, :2]).max())
    assert now == pytest.approx(tr.radius + 2 * sigma)
    assert tr.radius < now < grown < tracker.predict(tr, 2.0)[2]


def test_the_same_scans_give_the_same_tracks():
    known = grid_of(room())
    world = World(known, moving=[MovingDisc(0.3, ((1.0, 4.0),), velocity=(0.6, 0.0))])
    a = run(world, known, (4.0, 1.0, math.pi / 2), 30)[1]
    b = run(world, known, (4.0, 1.0, math.pi / 2), 30)[1]
    key = [[(tr.id, tr.x, tr.y, tr.vx, tr.vy, tr.radius, tr.cov.tobytes()) for tr in h]
           for _, h in a]
    assert key == [[(tr.id, tr.x, tr.y, tr.vx, tr.vy, tr.radius, tr.cov.tobytes()) for tr in h]
                   for _, h in b]
    assert ExportedTracker is Tracker


# ---------------------------------------------------------------- two discs
@pytest.mark.parametrize("robot", [(4.0, 1.0, math.pi / 2), (7.0, 1.0, 3 * math.pi / 4)],
                         ids=["below the crossing", "from the corner"])
def test_two_discs_crossing_keep_their_ids(robot):
    """A crosses left to right at 0.6 m/s, B comes down at 0.4 m/s through A's path; they
    pass 0.09 m apart (edge to edge). From below, B is hidden behind A for about a
    second: its track coasts and is found again."""
    known = grid_of(room())
    a = MovingDisc(0.3, ((1.5, 4.5),), velocity=(0.6, 0.0))
    b = MovingDisc(0.3, ((4.0, 7.0),), velocity=(0.0, -0.4))
    gap = min(np.hypot(*(a.position(t) - b.position(t))) for t in np.arange(0, 9, 0.01)) - 0.6
    assert 0.05 < gap < 0.15
    tracker, history = run(World(known, moving=[a, b]), known, robot, 90)
    ids = nearest_ids([a, b], history)
    for seq in ids:
        assert seq[3] is not None                           # confirmed early
        assert id_switches(seq) == (0, 0)
    assert set(ids[0]) - {None} != set(ids[1]) - {None}
    assert len(set(ids[0]) - {None}) == len(set(ids[1]) - {None}) == 1
    for disc, seq in zip((a, b), ids, strict=True):
        pos, vel = errors(disc, seq, history)
        assert rms(pos) < 0.05 and rms(vel) < 0.15, (rms(pos), rms(vel))
    if robot[0] == 4.0:                                     # B was hidden, not missed
        b_id = ids[1][-1]
        unseen = [tr.unseen for _, h in history for tr in h if tr.id == b_id]
        assert max(unseen) >= 5 and tracker.stats["deaths"] == 0


# ------------------------------------------------------------- static scenes
def test_a_mapped_scene_seen_by_a_moving_robot_gives_no_track():
    occ = room()
    g0 = grid_of(occ)
    for shape in (Shape("box", (2.0, 2.0, 2.6, 2.4)), Shape("box", (5.6, 5.8, 6.0, 6.8)),
                  Shape("disc", (6.6, 2.0, 0.35)), Shape("box", (1.0, 6.0, 3.0, 6.2))):
        occ |= rasterize(shape, g0)
    known = grid_of(occ)

    def pose(t):       # round the middle of the room, between the boxes
        a = 0.75 * t
        return 4.0 + 2.2 * math.cos(a), 4.0 + 1.6 * math.sin(a), a + math.pi / 2

    tracker, history = run(World(known), known, pose, 100, noise=0.02, seed=3)
    assert all(not tracks for _, tracks in history)
    assert tracker.stats["tracks_confirmed"] == 0 and tracker.stats["births"] == 0


@pytest.mark.parametrize("moving_robot", [False, True], ids=["robot still", "robot driving"])
def test_an_unmapped_box_is_tracked_as_standing_still(moving_robot):
    known = grid_of(room())
    box = Shape("box", (4.5, 4.0, 5.0, 4.4))
    world = World(known, add=[box])

    def pose(t):
        return (1.5 + 0.2 * t, 1.5 + 0.2 * t, 0.5) if moving_robot else (2.0, 2.0, 0.5)

    tracker, history = run(world, known, pose, 60)
    tracks = history[-1][1]
    assert len(tracks) == 1 and tracker.stats["tracks_confirmed"] == 1
    tr = tracks[0]
    assert math.hypot(tr.x - 4.75, tr.y - 4.2) < 0.15
    speeds = [h[0].speed for _, h in history[10:]]
    assert max(speeds) < 0.1, max(speeds)


def test_an_unmapped_wall_wider_than_any_disc_is_never_tracked():
    # a 3 m wall the map lacks: one wide cluster, no disc (the known map holds it)
    known = grid_of(room())
    world = World(known, add=[Shape("box", (2.0, 5.0, 5.0, 5.2))])
    tracker, history = run(world, known, (3.5, 2.0, 1.57), 30)
    assert history[-1][1] == [] and tracker.stats["births"] == 0
    # the same scene with a 0.4 m box instead: tracked (the cap is what left the wall out)
    world = World(known, add=[Shape("box", (3.3, 5.0, 3.7, 5.2))])
    tracker, history = run(world, known, (3.5, 2.0, 1.57), 30)
    assert len(history[-1][1]) == 1


# ------------------------------------------------------------- the beams
def disc_scans(n: int = 20):
    known = grid_of(room())
    disc = MovingDisc(0.3, ((2.0, 4.0),), velocity=(0.5, 0.0))
    world = World(known, moving=[disc])
    sc = RangeScanner(beams=360, max_range=8.0, noise_std=0.01)
    rng = np.random.default_rng(5)
    return known, disc, [sc.scan(world, 4.0, 1.5, 0.0, k * DT, rng) for k in range(n)]


def test_nan_and_inf_beams_are_ignored():
    known, disc, scans = disc_scans()
    tracker = Tracker.from_grid(known)
    # nothing but beams with no reading and beams that returned nothing
    empty = scans[0]._replace(ranges=np.where(np.arange(360) % 2 == 0, np.nan, np.inf))
    assert tracker.unexplained(empty).shape == (0, 2)
    assert tracker.update(empty, 0.0) == [] and tracker.stats["births"] == 0
    # the beams far from the disc's bearing made nan or inf: the same tracks
    plain, altered = Tracker.from_grid(known), Tracker.from_grid(known)
    for k, scan in enumerate(scans):
        c = disc.position(k * DT) - scan.origin
        off = np.abs(np.angle(np.exp(1j * (scan.angles - math.atan2(c[1], c[0]))))) > 0.6
        r = scan.ranges.copy()
        r[off & (np.arange(360) % 3 == 0)] = np.nan
        r[off & (np.arange(360) % 3 == 1)] = np.inf
        bent = scan._replace(ranges=r)
        u = plain.unexplained(scan)
        v = altered.unexplained(bent)
        assert np.isfinite(v).all()
        np.testing.assert_array_equal(u, v)
        a, b = plain.update(scan, k * DT), altered.update(bent, k * DT)
        assert [(t.id, t.x, t.y, t.vx, t.vy) for t in a] == [(t.id, t.x, t.y, t.vx, t.vy)
                                                             for t in b]
    assert len(a) == 1
    # a nan beam among the disc's returns only takes that return away
    tr = Tracker.from_grid(known)
    for k, scan in enumerate(scans):
        hit = np.flatnonzero(scan.hits)
        on_disc = hit[np.hypot(*(scan.points() - disc.position(k * DT)).T) < 0.35]
        assert len(on_disc) >= 8
        r = scan.ranges.copy()
        r[on_disc[1::3]] = np.nan
        out = tr.update(scan._replace(ranges=r), k * DT)
    c = disc.position((len(scans) - 1) * DT)
    assert len(out) == 1 and math.hypot(out[0].x - c[0], out[0].y - c[1]) < 0.05


def test_a_confirmed_track_is_deleted_after_max_misses():
    known, _, scans = disc_scans(12)
    empty_world = World(known)
    sc = RangeScanner(beams=360, max_range=8.0, noise_std=0.01)
    rng = np.random.default_rng(1)
    for max_misses in (5, 3):
        tracker = Tracker.from_grid(known, max_misses=max_misses)
        for k, scan in enumerate(scans):
            tracks = tracker.update(scan, k * DT)
        (tr,) = tracks
        t = len(scans) * DT
        for miss in range(1, max_misses + 1):  # the disc is gone: the scans see the wall
            tracks = tracker.update(sc.scan(empty_world, 4.0, 1.5, 0.0, t, rng), t)
            t += DT
            if miss < max_misses:
                assert [(x.id, x.misses, x.unseen) for x in tracks] == [(tr.id, miss, miss)]
        assert tracks == [] and tracker.tracks == []
        assert tracker.stats["deaths"] == 1


def test_a_tentative_track_is_deleted_after_tentative_misses():
    known, _, scans = disc_scans(2)
    tracker = Tracker.from_grid(known)
    assert tracker.update(scans[0], 0.0) == [] and tracker.update(scans[1], DT) == []
    (tent,) = tracker.tracks
    assert not tent.confirmed and tent.hits == 2
    sc = RangeScanner(beams=360, max_range=8.0)
    gone = sc.scan(World(known), 4.0, 1.5, 0.0, 0.2, np.random.default_rng(0))
    tracker.update(gone, 0.2)
    assert [x.unseen for x in tracker.tracks] == [1]
    tracker.update(gone, 0.3)
    assert tracker.tracks == []
    assert tracker.stats == {"updates": 4, "births": 1, "deaths": 1, "tracks_confirmed": 0,
                             "active": 0, "confirmed": 0}


def test_a_track_out_of_sight_coasts_until_max_hidden():
    """A half-circle scanner looks at the disc, then away from it: the disc is then
    hidden (no beam points at it), which is no miss; the track coasts at its velocity
    and is deleted after max_hidden scans without a hit."""
    known = grid_of(room())
    disc = MovingDisc(0.3, ((2.0, 4.0),), velocity=(0.5, 0.0))
    world = World(known, moving=[disc])
    sc = RangeScanner(beams=180, fov=math.pi, max_range=8.0, noise_std=0.01)
    rng = np.random.default_rng(2)
    tracker = Tracker.from_grid(known, max_hidden=8)
    for k in range(15):
        tracks = tracker.update(sc.scan(world, 4.0, 1.5, math.pi / 2, k * DT, rng), k * DT)
    (tr,) = tracks
    for k in range(15, 23):
        t = k * DT
        tracks = tracker.update(sc.scan(world, 4.0, 1.5, -math.pi / 2, t, rng), t)
        if k < 22:
            (now,) = tracks
            assert (now.id, now.misses, now.unseen) == (tr.id, 0, k - 14)
            assert now.x == pytest.approx(tr.x + tr.vx * (t - 1.4))
    assert tracks == [] and tracker.stats["deaths"] == 1


# ---------------------------------------------------- the parts on their own
def brute_unexplained(points, occ, frame, tol_cells, edge_is_wall):
    """A point is explained when some blocked square (or, with a wall at the edge, the
    outside of the map) is within tol_cells * res of it: every square tried."""
    h, w = occ.shape
    keep = []
    for x, y in points:
        px, py = (x - frame.ox) / frame.res, (y - frame.oy) / frame.res  # in cell units
        best = math.inf
        for j, i in zip(*np.nonzero(occ), strict=True):
            x0, y0 = i, h - 1 - j                                       # lower-left corner
            dx = max(x0 - px, 0.0, px - (x0 + 1))
            dy = max(y0 - py, 0.0, py - (y0 + 1))
            best = min(best, math.hypot(dx, dy))
        if edge_is_wall:
            best = min(best, max(0.0, min(px, w - px, py, h - py)))
        keep.append(best > tol_cells)
    return np.array(keep)


@pytest.mark.parametrize("edge_is_wall", [True, False])
@pytest.mark.parametrize("tol", [0.0, 1.5, 2.7])
def test_unexplained_returns_match_a_brute_force_over_every_square(tol, edge_is_wall):
    rng = np.random.default_rng(int(tol * 10) + edge_is_wall)
    occ = rng.random((14, 18)) < 0.08
    g = GridMap.from_occupancy(occ, resolution=0.25, origin=(-1.0, 0.5, 0.0))
    f = Frame(g)
    tracker = Tracker(occ, f, static_tolerance=tol, edge_is_wall=edge_is_wall)
    origin = (1.2, 2.1)
    angles = rng.uniform(-math.pi, math.pi, 1500)
    ranges = rng.uniform(0.0, 5.0, 1500)
    ranges[::50] = np.inf
    ranges[1::50] = np.nan
    scan = Scan(origin, 0.3, angles, ranges, 5.0)
    pts = scan.points()
    want = brute_unexplained(pts, occ, f, tol, edge_is_wall)
    got = tracker.unexplained(scan)
    assert 0 < want.sum() < len(want)
    np.testing.assert_allclose(got, pts[want], atol=1e-12)


def test_clusters_drop_the_small_ones():
    tracker = Tracker.from_grid(grid_of(room()), cluster_radius=0.2, min_points=3)
    line = np.column_stack([np.arange(10) * 0.15, np.zeros(10)])    # one chain of 10
    pair = np.array([[5.0, 5.0], [5.1, 5.0]])                        # too few
    far = np.column_stack([np.arange(4) * 0.19 + 3.0, np.full(4, 3.0)])
    labels, n = tracker.clusters(np.vstack([line, pair, far]))
    assert n == 2
    assert len(set(labels[:10])) == 1 and (labels[10:12] == -1).all()
    assert len(set(labels[12:])) == 1 and labels[0] != labels[12] and labels[0] >= 0
    labels, n = tracker.clusters(np.zeros((0, 2)))
    assert labels.shape == (0,) and n == 0


def test_the_circle_fit_and_its_fallbacks():
    tracker = Tracker.from_grid(grid_of(room()))
    sensor = Scan((3.0, 0.0), 0.0, np.zeros(0), np.zeros(0), 8.0)
    rng = np.random.default_rng(0)
    a = np.linspace(-2.6, -0.5, 20)
    # a noisy arc facing the sensor: fitted, to the centimetre
    arc = np.column_stack([3 + 0.3 * np.cos(a), 2 + 0.3 * np.sin(a)])
    m = tracker.measure(sensor, arc + rng.normal(0, 0.005, arc.shape), np.zeros(20, int), 1)
    assert m["fitted"][0] and np.hypot(*(m["centre"][0] - (3, 2))) < 0.02
    assert abs(m["radius"][0] - 0.3) < 0.02
    # the inside of a ring (concave towards the sensor): the centre would lie in front
    ring = np.column_stack([3 + 1.5 * np.cos(-a), -1.0 + 1.5 * np.sin(-a)])
    m = tracker.measure(sensor, ring, np.zeros(20, int), 1)
    assert not m["fitted"][0]
    # too large a circle: a wall; the centroid moved back by half the extent
    big = np.column_stack([3 + 3.0 * np.cos(a / 8 - 1.57), 5 + 3.0 * np.sin(a / 8 - 1.57)])
    m = tracker.measure(sensor, big, np.zeros(20, int), 1)
    assert not m["fitted"][0]
    c = big.mean(axis=0)
    u = (c - (3.0, 0.0)) / np.hypot(*(c - (3.0, 0.0)))
    np.testing.assert_allclose(m["centre"][0], c + u * m["extent"][0] / 2)
    # too few returns for a fit
    m = tracker.measure(sensor, arc[::5], np.zeros(4, int), 1)
    assert not m["fitted"][0] and m["radius"][0] == pytest.approx(m["extent"][0] / 2)


def test_a_cluster_cut_by_something_in_front_is_flagged():
    """A disc half behind a nearer one: its cluster is cut on that side."""
    known = grid_of(room())
    near = MovingDisc(0.2, ((3.95, 3.0),), velocity=(0.0, 0.0))
    far = MovingDisc(0.3, ((4.3, 5.5),), velocity=(0.0, 0.0))
    sc = RangeScanner(beams=720, max_range=8.0)
    scan = sc.scan(World(known, moving=[near, far]), 4.0, 1.0, 0.0, 0.0,
                   np.random.default_rng(0))
    tracker = Tracker.from_grid(known)
    pts, beams = tracker._unexplained(scan)
    labels, n = tracker.clusters(pts)
    m = tracker.measure(scan, pts, labels, n, beams)
    assert n == 2
    k_near = int(np.argmin(np.hypot(*(m["centroid"] - (4.0, 1.0)).T)))
    assert not m["cut"][k_near] and m["cut"][1 - k_near]
    assert not tracker.measure(scan, pts, labels, n)["cut"].any()    # without beams


# ------------------------------------------------------------- the options
@pytest.mark.parametrize(("key", "value"), [
    ("static_tolerance", -1.0), ("cluster_radius", 0.0), ("cluster_radius", math.nan),
    ("min_points", 0), ("min_points", 2.5), ("min_points", True), ("fit_min_points", 2),
    ("fit_min_bulge", -0.1), ("min_radius", 0.0), ("max_radius", math.inf),
    ("accel_std", -0.5), ("meas_std", 0.0), ("init_speed_std", "1"), ("gate", 0.0),
    ("confirm_hits", 0), ("max_misses", 0), ("max_hidden", 0), ("tentative_misses", -1),
    ("edge_is_wall", "yes"), ("no_such_option", 1),
])
def test_bad_options_are_refused_by_name(key, value):
    with pytest.raises(InvalidOption, match=key):
        Tracker.from_grid(grid_of(room()), **{key: value})


def test_other_bad_input_is_refused():
    known = grid_of(room())
    with pytest.raises(InvalidOption, match="min_radius"):
        Tracker.from_grid(known, min_radius=0.5, max_radius=0.5)
    with pytest.raises(InvalidOption, match="does not match"):
        Tracker(np.zeros((5, 5), bool), Frame(known))
    tracker = Tracker.from_grid(known)
    assert set(tracker.params) == set(DEFAULTS)
    scan = Scan((4.0, 4.0), 0.0, np.zeros(1), np.array([np.inf]), 8.0)
    tracker.update(scan, 1.0)
    tracker.update(scan, 1.0)                  # the same time again is fine
    with pytest.raises(InvalidOption, match="before the last"):
        tracker.update(scan, 0.5)
    with pytest.raises(InvalidOption, match="finite"):
        tracker.update(scan, math.nan)
    tr = Track(1, 0.0, 0.0, 0.0, 0.0, 0.2, np.eye(4), 3, 0, 0.2, True, 0, 0.2)
    with pytest.raises(InvalidOption, match="dt"):
        tracker.predict(tr, -1.0)
