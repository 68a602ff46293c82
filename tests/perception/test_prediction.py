"""Predictions of moving obstacles, and the perception pipeline that feeds the known map.

Checked against the simulated truth: a disc at constant velocity is predicted with its
velocity; the predicted radius bounds the tracker's own two-sigma disc; a moving disc
leaves no trail in the known map; an unmapped box seen from a robot driving past is
never taken for a moving obstacle (its cells stay blocked).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from navlab.core.errors import InvalidOption
from navlab.core.grid import GridMap
from navlab.perception.known_map import KnownMap
from navlab.perception.pipeline import Perception, _merge
from navlab.perception.prediction import Moving, OraclePredictor, TrackedPredictor
from navlab.perception.tracking import Tracker
from navlab.sim.sensor import RangeScanner
from navlab.sim.world import MovingDisc, Shape, World


def _room(w=60, h=40, res=0.1, box=None):
    """A walled room as the robot's map; the truth adds ``box`` (metres) if given."""
    occ = np.zeros((h, w), bool)
    occ[0, :] = occ[-1, :] = occ[:, 0] = occ[:, -1] = True
    known = GridMap.from_occupancy(occ, resolution=res)
    add = [Shape("box", box)] if box is not None else []
    return known, add


def _scan(known, add, origin, t, discs=(), noise=0.0, rng=None):
    """The simulator's scan at ``origin`` (heading 0): the map, ``add`` and the discs."""
    world = World(known, add=add, moving=discs)
    sensor = RangeScanner(beams=360, max_range=4.0, noise_std=noise)
    return sensor.scan(world, origin[0], origin[1], 0.0, t,
                       rng if rng is not None else np.random.default_rng(0))


def _km(known):
    """The robot's map as the navigator makes it for a scan noise of 0.01 m."""
    return KnownMap(known, depth=0.03 + 1e-6)


def _disc(start, v, r=0.25):
    return [MovingDisc(r, (tuple(start),), velocity=tuple(v))]


def test_a_disc_at_constant_velocity_is_predicted_with_its_velocity_and_a_bounding_radius():
    known, add = _room()
    rng = np.random.default_rng(3)
    tracker = Tracker(known.occupancy, _km(known).frame)
    pred = TrackedPredictor(tracker, horizon=3.0)
    v = np.array([0.4, -0.2])
    discs = _disc((1.5, 2.8), v)
    moved = None
    for k in range(40):
        t = 0.1 * k
        c = np.array([1.5, 2.8]) + t * v
        tracker.update(_scan(known, add, (3.0, 1.0), t, discs, 0.01, rng), t)
        m = pred.predict(t)
        if len(m):
            moved = m
            assert np.hypot(*(m.xy[0] - c)) < 0.1
    assert moved is not None and len(moved) == 1
    np.testing.assert_allclose(moved.v[0], v, atol=0.08)
    assert abs(moved.radius[0] - 0.25) < 0.1
    # radius + growth * tau bounds the tracker's own two-sigma disc over the horizon
    tr = next(tr for tr in tracker.tracks if tr.id == moved.ids[0])
    r0 = tracker.predict(tr, 0.0)[2]
    for tau in np.linspace(0.0, 3.0, 31):     # up to the predictor's cap on the growth
        want = min(tracker.predict(tr, tau)[2], r0 + pred.max_growth * tau)
        assert r0 + moved.growth[0] * tau >= want - 5e-3, tau


def test_a_prediction_carries_the_disc_to_the_asked_time():
    known, add = _room()
    tracker = Tracker(known.occupancy, _km(known).frame, meas_std=0.02)
    pred = TrackedPredictor(tracker)
    discs = _disc((1.0, 2.8), (0.5, 0.0))
    for k in range(30):
        t = 0.1 * k
        tracker.update(_scan(known, add, (3.0, 1.0), t, discs), t)
    now = pred.predict(2.9)
    later = pred.predict(3.4)          # half a second after the last scan
    np.testing.assert_allclose(later.xy - now.xy, 0.5 * now.v, atol=1e-9)
    assert later.radius[0] > now.radius[0]


def test_an_unmapped_box_seen_while_driving_past_is_not_a_moving_obstacle():
    known, add = _room(box=(2.8, 2.4, 3.4, 3.0))     # a 0.6 m box the map lacks
    per = Perception(_km(known), noise_std=0.01)
    rng = np.random.default_rng(0)
    box_cells = World(known, add=add).true.occupancy & ~known.occupancy
    for k in range(60):
        x = 0.8 + 0.07 * k                          # driving past it at 0.7 m/s
        moving, _ = per.update(_scan(known, add, (x, 1.2), 0.1 * k, noise=0.01, rng=rng),
                               0.1 * k)
        assert len(moving) == 0, (k, moving.to_list())
    # what the scans saw of it is in the known map
    seen = per.known.observed & box_cells
    assert seen.sum() >= 6


def test_a_moving_disc_leaves_no_trail_in_the_known_map():
    known, add = _room()
    per = Perception(_km(known), noise_std=0.01)
    blind = _km(known)
    rng1, rng2 = np.random.default_rng(1), np.random.default_rng(1)
    discs = _disc((1.0, 2.6), (0.5, 0.0))
    most_blind = 0
    for k in range(60):
        t = 0.1 * k
        moving, _ = per.update(_scan(known, add, (3.0, 1.0), t, discs, 0.01, rng1), t)
        blind.integrate(_scan(known, add, (3.0, 1.0), t, discs, 0.01, rng2))
        most_blind = max(most_blind, int(blind.observed.sum()))
        if k >= 20:       # once it is known to move, none of its cells is in the map
            assert len(moving) == 1
            assert int(per.known.observed.sum()) == 0, k
    assert most_blind >= 5        # the map alone keeps the disc's face as blocked cells


def test_without_prediction_the_known_map_is_as_before():
    known, add = _room()
    rng1, rng2 = np.random.default_rng(5), np.random.default_rng(5)
    per = Perception(_km(known), prediction="none")
    plain = _km(known)
    discs = _disc((1.0, 2.6), (0.5, 0.0))
    for k in range(20):
        t = 0.1 * k
        m, ch = per.update(_scan(known, add, (3.0, 1.0), t, discs, 0.01, rng1), t)
        ch2 = plain.integrate(_scan(known, add, (3.0, 1.0), t, discs, 0.01, rng2))
        assert len(m) == 0
        np.testing.assert_array_equal(ch, ch2)
    np.testing.assert_array_equal(per.known.observed, plain.observed)


class _Truth:
    def __init__(self, v):
        self.v = np.asarray(v, float)

    def moving_truth(self, t):
        return (np.array([[1.0, 2.6]]) + t * self.v, self.v.reshape(1, 2), np.array([0.25]))


def test_the_oracle_predicts_the_truth_and_its_returns_mark_nothing():
    known, add = _room()
    world = _Truth([0.5, 0.0])
    per = Perception(_km(known), prediction="oracle", world=world, noise_std=0.01)
    rng = np.random.default_rng(2)
    discs = _disc((1.0, 2.6), (0.5, 0.0))
    for k in range(10):
        t = 0.1 * k
        xy, _, _ = world.moving_truth(t)
        m, _ = per.update(_scan(known, add, (3.0, 1.0), t, discs, 0.01, rng), t)
        np.testing.assert_allclose(m.xy, xy)
        np.testing.assert_allclose(m.v, [[0.5, 0.0]])
        assert m.growth.tolist() == [0.0]
    assert int(per.known.observed.sum()) == 0
    p = OraclePredictor(world).predict(2.0)
    np.testing.assert_allclose(p.at(1.0)[0], world.moving_truth(3.0)[0])


def test_perception_options_are_checked():
    known, _add = _room()
    with pytest.raises(InvalidOption, match="prediction"):
        Perception(_km(known), prediction="psychic")
    with pytest.raises(InvalidOption, match="oracle"):
        Perception(_km(known), prediction="oracle")
    with pytest.raises(InvalidOption, match="min_travel"):
        TrackedPredictor(None, min_travel=-1.0)
    with pytest.raises(InvalidOption, match="gate"):
        Perception(_km(known), tracker={"gate": -2})


def test_merged_changes_are_the_net_change():
    a = np.array([[1, 1, 1], [2, 2, 1], [3, 3, 0]])
    b = np.array([[2, 2, 0], [4, 4, 0]])             # clears a new mark and an old one
    got = {tuple(r) for r in _merge(a, b).tolist()}
    assert got == {(1, 1, 1), (3, 3, 0), (4, 4, 0)}


def test_moving_at_and_empty():
    m = Moving(0.0, np.array([7]), np.array([[0.0, 0.0]]), np.array([[1.0, 0.0]]),
               np.array([0.2]), np.array([0.1]))
    xy, r = m.at(2.0)
    assert xy.tolist() == [[2.0, 0.0]] and math.isclose(r[0], 0.4)
    assert len(Moving.empty()) == 0 and m.to_list()[0]["id"] == 7


def test_someone_walking_at_the_robot_is_found_moving_by_the_space_they_walk_into():
    """A person walking straight at the robot, first seen 3.5 m away, hides their own
    birth place: only the cue (their returns land in cells the beams crossed since the
    track was born) finds them moving, as soon as the speed is sure and before they
    have travelled ``min_travel`` (0.5 m, 1.25 s at 0.4 m/s). Without it, not in the
    whole walk."""
    known, add = _room(w=80)
    origin = (1.0, 2.0)
    v = (-0.4, 0.0)
    rng1, rng2 = np.random.default_rng(2), np.random.default_rng(2)
    cue = Perception(_km(known), noise_std=0.01)
    plain = Perception(_km(known), noise_std=0.01, free_space_cue=False)
    discs = _disc((4.75, 2.0), v)
    first = {}
    first_seen = None
    for k in range(60):
        t = 0.1 * k
        scan = _scan(known, add, origin, t, discs, 0.01, rng1)
        if first_seen is None and (cue.tracker.beam_track > 0).any():
            first_seen = t
        m, _ = cue.update(scan, t)
        mp, _ = plain.update(_scan(known, add, origin, t, discs, 0.01, rng2), t)
        if len(m) and "cue" not in first:
            first["cue"] = t
        if len(mp) and "plain" not in first:
            first["plain"] = t
    assert first_seen is not None and "cue" in first and "plain" not in first, first
    assert first["cue"] < first_seen + 0.5 / 0.4, (first, first_seen)


def test_an_obstacle_put_down_where_the_robot_saw_free_space_is_not_a_mover():
    """A box appears (drawn in the playground, dropped) in space the robot's beams had
    crossed; as the robot drives past, its visible faces slide as a person's would, and
    the place of the centre fitted to them was seen free, but before the box came:
    no beam has crossed it since. It is never moving, and goes into the known map."""
    for box, y0, seed in [((3.0, 1.9, 3.1, 3.2), 1.0, 0),      # a thin wall
                          ((3.0, 2.0, 3.4, 3.4), 1.4, 1)]:     # a long box
        known, add = _room(box=box)
        per = Perception(_km(known), noise_std=0.01)
        rng = np.random.default_rng(seed)
        box_cells = World(known, add=add).true.occupancy & ~known.occupancy
        for k in range(70):
            x = 0.8 + 0.06 * k                      # driving past it at 0.6 m/s
            scan = _scan(known, add if k >= 10 else [], (x, y0), 0.1 * k, noise=0.01,
                         rng=rng)
            moving, _ = per.update(scan, 0.1 * k)
            assert len(moving) == 0, (box, k, moving.to_list())
        # its cells had been seen free before it came; what the scans saw is in the map
        assert per.known.seen_free_since(np.argwhere(box_cells)[:, ::-1], 0).sum() > 0
        assert (per.known.observed & box_cells).sum() >= 8


def test_a_person_who_stops_goes_into_the_map_and_moves_again_when_they_walk_on():
    """Walking at 0.5 m/s across the robot's view, standing for 4 s, walking on: moving,
    then (after ``stand_time``) an obstacle of the known map, then moving again with
    the cells they stood on cleared."""
    known, add = _room()
    per = Perception(_km(known), noise_std=0.01, stand_time=2.0)
    rng = np.random.default_rng(6)

    def where(t):            # x along y = 2.8: walk 2 s, stand 4 s, walk on
        return 1.0 + 0.5 * min(t, 2.0) + 0.5 * max(t - 6.0, 0.0)

    state = []
    for k in range(100):
        t = 0.1 * k
        discs = [MovingDisc(0.25, ((where(t), 2.8),), velocity=(0.0, 0.0))]
        moving, _ = per.update(_scan(known, add, (3.0, 1.0), t, discs, 0.01, rng), t)
        near = per.known.observed[:, :].sum()
        state.append((t, len(moving), int(near)))
    walking1 = [n for t, n, _ in state if 1.5 <= t < 2.0]
    standing = [(n, c) for t, n, c in state if 5.0 <= t < 6.0]
    walking2 = [(n, c) for t, n, c in state if 8.5 <= t < 10.0]
    assert all(n == 1 for n in walking1), state
    assert all(n == 0 and c >= 4 for n, c in standing), state      # in the map
    assert all(n == 1 for n, _ in walking2) and walking2[-1][1] == 0, state
