"""``navlab.core.suggest``: the closest valid names to a mistyped one."""

from __future__ import annotations

import pytest

from navlab.core.suggest import close_matches, did_you_mean, unknown_name, with_suggestion

PLANNERS = ["bfs", "dfs", "dijkstra", "greedy", "astar", "bidirectional", "jps", "lpastar",
            "dstar-lite", "theta-star", "prm", "rrt", "rrt-connect", "rrt-star",
            "informed-rrt-star", "visibility-graph", "voronoi", "potential-field"]


@pytest.mark.parametrize("typed, expected", [
    ("astr", "astar"),
    ("dijsktra", "dijkstra"),
    ("dijstra", "dijkstra"),
    ("dstarlite", "dstar-lite"),
    ("DStar_Lite", "dstar-lite"),
    ("A-Star", "astar"),
    ("thetastar", "theta-star"),
    ("rrtstar", "rrt-star"),
    ("potential", "potential-field"),
    ("visibility", "visibility-graph"),
])
def test_the_intended_planner_comes_first(typed, expected):
    hits = close_matches(typed, PLANNERS)
    assert hits and hits[0] == expected, hits


@pytest.mark.parametrize("typed, choices, expected", [
    ("euclidian", ["zero", "manhattan", "chebyshev", "octile", "euclidean", "auto"],
     ["euclidean"]),
    ("utrap", ["bug-spiral", "corridor-box", "crossing", "u-trap"], ["u-trap"]),
    ("dwaa", ["dwa", "pure-pursuit", "bug0", "bug1", "bug2", "vfh", "nd"], ["dwa"]),
    ("pure_pursuit", ["dwa", "pure-pursuit"], ["pure-pursuit"]),
    ("safst", ["shortest", "balanced", "safest"], ["safest"]),
    ("ful", ["known", "full", "path"], ["full"]),
])
def test_other_names(typed, choices, expected):
    assert close_matches(typed, choices) == expected


def test_no_guess_for_a_valid_name_a_far_one_or_a_non_string():
    assert close_matches("astar", PLANNERS) == []
    assert close_matches("rocket", PLANNERS) == []
    assert close_matches("", PLANNERS) == []
    assert close_matches(["astar"], PLANNERS) == []
    assert close_matches(3, ["3"]) == []
    assert did_you_mean("rocket", PLANNERS) == ""


def test_at_most_n_and_only_the_close_ones():
    assert len(close_matches("rrt-", PLANNERS)) <= 3
    assert close_matches("rrt-", PLANNERS, n=1) == ["rrt"]


def test_message_helpers():
    assert did_you_mean("astr", ["astar"]) == "did you mean 'astar'?"
    assert did_you_mean("lpa", ["lpastar", "lpa-lite"]) == "did you mean 'lpastar' or 'lpa-lite'?"
    assert with_suggestion("bad.", "astr", ["astar"]) == "bad; did you mean 'astar'?"
    assert with_suggestion("bad.", "zzz", ["astar"]) == "bad."
    assert unknown_name("planner", "astr", ["bfs", "astar"]) == (
        "unknown planner 'astr'; choose one of bfs, astar; did you mean 'astar'?")
    assert unknown_name("planner", [1], ["bfs"]) == "unknown planner [1]; choose one of bfs"
