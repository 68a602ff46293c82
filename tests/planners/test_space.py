"""GridGraph's per-map derived structures: built once, also when one build needs another."""

from __future__ import annotations

import threading

import numpy as np

from navlab.core.grid import GridMap
from navlab.core.problem import MoveModel
from navlab.planners.graph.space import GridGraph


def test_a_derived_build_may_ask_for_another_and_each_is_built_once():
    g = GridGraph(GridMap.from_occupancy(np.zeros((5, 7), bool)), MoveModel())
    builds = []

    def inner(gg):
        builds.append("inner")
        return gg.free_padded().sum()

    def outer(gg):
        builds.append("outer")
        return gg.derived("inner", inner) + 1

    out = []
    t = threading.Thread(target=lambda: out.append(g.derived("outer", outer)), daemon=True)
    t.start()
    t.join(10)
    assert not t.is_alive(), "nested derived() deadlocked"
    assert out == [5 * 7 + 1]
    assert g.derived("outer", outer) == out[0] and builds == ["outer", "inner"]


def test_threads_asking_at_once_share_one_build():
    g = GridGraph(GridMap.from_occupancy(np.zeros((3, 3), bool)), MoveModel())
    calls = []
    gate = threading.Barrier(4)

    def build(gg):
        calls.append(1)
        return object()

    got = []

    def ask():
        gate.wait()
        got.append(g.derived("k", build))

    ts = [threading.Thread(target=ask) for _ in range(4)]
    for t in ts:
        t.start()
    for t in ts:
        t.join(10)
    assert len(calls) == 1 and len({id(x) for x in got}) == 1
