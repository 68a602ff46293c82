"""Dubins curves (issue 27, item 2), checked against OMPL and against the geometry.

* Against OMPL's ``DubinsStateSpace`` (PyPI ``ompl``): the length of the shortest path
  between 10,000 random pose pairs (random radii), equal to 1e-9 relative.
* Against the geometry: the pieces, integrated exactly, end at the goal pose; the
  samples are at most a step apart along the curve; the length is the pieces' sum;
  no curvature above ``1 / radius`` (each piece an arc of that radius or straight).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from navlab.core.errors import InvalidOption
from navlab.curves import WORDS, dubins, dubins_length, dubins_lengths


def _pairs(n, seed):
    rng = np.random.default_rng(seed)
    q0 = np.column_stack([rng.uniform(-10, 10, n), rng.uniform(-10, 10, n),
                          rng.uniform(-math.pi, math.pi, n)])
    q1 = np.column_stack([rng.uniform(-10, 10, n), rng.uniform(-10, 10, n),
                          rng.uniform(-math.pi, math.pi, n)])
    # some near each other (the loops RLR / LRL), some on top of each other
    q1[: n // 5, :2] = q0[: n // 5, :2] + rng.normal(0, 0.8, (n // 5, 2))
    q1[:5] = q0[:5]
    r = rng.uniform(0.2, 3.0, n)
    return q0, q1, r


def test_the_length_is_ompls_on_ten_thousand_pairs():
    ob = pytest.importorskip("ompl.base", reason="OMPL's Python bindings (PyPI ompl) "
                             "are the reference")
    q0, q1, r = _pairs(10_000, 0)
    worst = 0.0
    words = set()
    # one space of radius 1, the poses' positions scaled by 1 / r (lengths scale by r)
    sp = ob.DubinsStateSpace(1.0)
    s0, s1 = sp.allocState(), sp.allocState()
    for a, b, rad in zip(q0, q1, r, strict=True):
        s0.setX(a[0] / rad), s0.setY(a[1] / rad), s0.setYaw(a[2])
        s1.setX(b[0] / rad), s1.setY(b[1] / rad), s1.setYaw(b[2])
        want = sp.distance(s0, s1) * rad
        c = dubins(a, b, rad)
        words.add(c.word)
        got = c.length
        assert math.isclose(got, dubins_length(a, b, rad), rel_tol=1e-12, abs_tol=1e-12)
        worst = max(worst, abs(got - want) / max(want, 1e-12))
    assert worst <= 1e-9, worst
    assert words == set(WORDS)            # every word was the shortest somewhere


def test_the_batch_is_the_one_by_one_length():
    q0, q1, _r = _pairs(500, 3)
    want = [dubins(a, b, 2.0).length for a, b in zip(q0, q1, strict=True)]
    np.testing.assert_allclose(dubins_lengths(q0, q1, 2.0), want, rtol=1e-12)
    np.testing.assert_allclose(dubins_lengths(q0, q1[0], 2.0),
                               [dubins_length(a, q1[0], 2.0) for a in q0], rtol=1e-12)


def test_the_pieces_end_at_the_goal_and_the_samples_are_a_step_apart():
    q0, q1, r = _pairs(2000, 1)
    step = 0.05
    for a, b, rad in zip(q0, q1, r, strict=True):
        c = dubins(a, b, rad)
        assert [k for k, _s in c.segments] == list(c.word)
        assert math.isclose(c.length, sum(s for _k, s in c.segments), rel_tol=1e-12,
                            abs_tol=1e-12)
        assert all(s >= 0 for _k, s in c.segments)          # forward only
        p = c.sample(step)
        np.testing.assert_allclose(p[0], [a[0], a[1], math.remainder(a[2], math.tau)],
                                   atol=1e-12)
        np.testing.assert_allclose(p[-1, :2], b[:2], atol=1e-9 * max(1.0, c.length))
        assert abs(math.remainder(p[-1, 2] - b[2], math.tau)) < 1e-9
        chords = np.hypot(*np.diff(p[:, :2], axis=0).T)
        assert chords.max(initial=0.0) <= step + 1e-12
        # the curvature at most 1 / radius: between samples, a chord c of an arc of
        # radius r turns by 2 asin(c / 2r); a tighter arc would turn more
        turn = np.abs(np.remainder(np.diff(p[:, 2]) + math.pi, math.tau) - math.pi)
        limit = 2.0 * np.arcsin(np.minimum(chords / (2.0 * rad), 1.0))
        assert np.all(turn <= limit + 1e-9)
        # the sampled length is the curve's (chords of arcs a step long, to step^2)
        assert c.length - 1e-9 <= chords.sum() + step * step / rad * len(chords) + 1e-9
        assert chords.sum() <= c.length + 1e-9


def test_bad_poses_and_radii_get_one_line():
    with pytest.raises(InvalidOption, match="radius"):
        dubins((0, 0, 0), (1, 0, 0), 0.0)
    with pytest.raises(InvalidOption, match="q1"):
        dubins((0, 0, 0), (1, 0), 1.0)
    with pytest.raises(InvalidOption, match="finite"):
        dubins((0, 0, math.nan), (1, 0, 0), 1.0)
    with pytest.raises(InvalidOption, match="step"):
        dubins((0, 0, 0), (1, 0, 0), 1.0).sample(0)


def test_a_quarter_circle_is_not_lost_to_rounding():
    # the tangent words at the edge of existing: a square root of -1e-16 (the lattice's
    # primitives end exactly on such poses)
    for r in (1.0, 3.0, 4.0, 7.5):
        assert dubins_length((0, 0, 0), (r, r, math.pi / 2), r) == pytest.approx(
            math.pi / 2 * r, rel=1e-12)
        assert dubins_length((0, 0, 0), (r, -r, -math.pi / 2), r) == pytest.approx(
            math.pi / 2 * r, rel=1e-12)
