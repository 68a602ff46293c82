"""Reeds-Shepp curves (issue 27, item 2), checked against OMPL and against the geometry.

* Against OMPL's ``ReedsSheppStateSpace`` (PyPI ``ompl``): the shortest path's length
  between 10,000 random pose pairs (random radii), equal to 1e-9 relative; every
  family (CSC, CCC, CCCC, CCSC, CCSCC) is the shortest somewhere.
* Against the geometry: the signed pieces, integrated exactly (negative: reverse),
  end at the goal pose; the samples are at most a step apart; curvature at most 1/r;
  never longer than the forward-only Dubins curve.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from navlab.core.errors import InvalidOption
from navlab.curves import dubins_length, reeds_shepp, reeds_shepp_length, reeds_shepp_lengths
from tests.curves.test_dubins import _pairs


def _family(word):
    """The word's family (CSCC is CCSC driven backwards: the same family)."""
    w = word.replace("L", "C").replace("R", "C")
    return "CCSC" if w == "CSCC" else w


def test_the_length_is_ompls_on_ten_thousand_pairs():
    ob = pytest.importorskip("ompl.base", reason="OMPL's Python bindings (PyPI ompl) "
                             "are the reference")
    q0, q1, r = _pairs(10_000, 2)
    sp = ob.ReedsSheppStateSpace(1.0)      # positions scaled by 1 / r
    s0, s1 = sp.allocState(), sp.allocState()
    worst = 0.0
    families = set()
    for a, b, rad in zip(q0, q1, r, strict=True):
        s0.setX(a[0] / rad), s0.setY(a[1] / rad), s0.setYaw(a[2])
        s1.setX(b[0] / rad), s1.setY(b[1] / rad), s1.setYaw(b[2])
        want = sp.distance(s0, s1) * rad
        c = reeds_shepp(a, b, rad)
        families.add(_family(c.word))
        assert math.isclose(c.length, reeds_shepp_length(a, b, rad), rel_tol=1e-12,
                            abs_tol=1e-12)
        worst = max(worst, abs(c.length - want) / max(want, 1e-12))
    assert worst <= 1e-9, worst
    assert families == {"CSC", "CCC", "CCCC", "CCSC", "CCSCC"}, families


def test_the_batch_is_the_one_by_one_length():
    q0, q1, _r = _pairs(500, 3)
    want = [reeds_shepp(a, b, 2.0).length for a, b in zip(q0, q1, strict=True)]
    np.testing.assert_allclose(reeds_shepp_lengths(q0, q1, 2.0), want, rtol=1e-12)
    np.testing.assert_allclose(reeds_shepp_lengths(q0, q1[0], 2.0),
                               [reeds_shepp_length(a, q1[0], 2.0) for a in q0], rtol=1e-12)


def test_the_pieces_end_at_the_goal_and_reverse_where_they_are_negative():
    q0, q1, r = _pairs(2000, 3)
    step = 0.05
    reversed_any = False
    for a, b, rad in zip(q0, q1, r, strict=True):
        c = reeds_shepp(a, b, rad)
        assert math.isclose(c.length, sum(abs(s) for _k, s in c.segments), rel_tol=1e-12,
                            abs_tol=1e-12)
        assert c.length <= dubins_length(a, b, rad) + 1e-9     # reversing may only help
        reversed_any |= any(s < 0 for _k, s in c.segments)
        p = c.sample(step)
        np.testing.assert_allclose(p[-1, :2], b[:2], atol=1e-9 * max(1.0, c.length))
        assert abs(math.remainder(p[-1, 2] - b[2], math.tau)) < 1e-9
        chords = np.hypot(*np.diff(p[:, :2], axis=0).T)
        assert chords.max(initial=0.0) <= step + 1e-12
        turn = np.abs(np.remainder(np.diff(p[:, 2]) + math.pi, math.tau) - math.pi)
        assert np.all(turn <= 2.0 * np.arcsin(np.minimum(chords / (2.0 * rad), 1.0)) + 1e-9)
        # a reverse piece moves the robot against its heading
        pos = 0
        for kind, s in c.segments:
            n = max(math.ceil(abs(s) / step), 1) if s else 0
            if kind == "S" and n:
                d = p[pos + n, :2] - p[pos, :2]
                head = np.array([math.cos(p[pos, 2]), math.sin(p[pos, 2])])
                assert math.copysign(1.0, float(d @ head)) == math.copysign(1.0, s)
            pos += n
    assert reversed_any


def test_bad_input_gets_one_line():
    with pytest.raises(InvalidOption, match="radius"):
        reeds_shepp((0, 0, 0), (1, 0, 0), -1.0)
    with pytest.raises(InvalidOption, match="q0"):
        reeds_shepp("abc", (1, 0, 0), 1.0)
