""""Did you mean ...?": the valid names closest to a mistyped one.

One helper for every name a user types (planners, controllers, heuristics,
objectives, scenarios, re-planners, the command line's enumerated choices), so that
the library's errors and the command line's suggest alike.

Names are compared after normalisation: case, ``_`` against ``-``, spaces, and a
missing ``-`` do not matter (``A_Star`` and ``dstarlite`` find ``astar`` and
``dstar-lite``); then a name that starts like a valid one (``pure`` finds
``pure-pursuit``), then the names most similar by :mod:`difflib`'s ratio (that of
:func:`difflib.get_close_matches`) for typos (``dijsktra``): the closest one, and
any other about as close.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable

__all__ = ["close_matches", "did_you_mean", "unknown_name", "with_suggestion"]


def _key(name: str) -> str:
    """The name as it is compared: lower case, without ``-``, ``_`` and spaces."""
    return "".join(ch for ch in name.casefold() if ch not in "-_ ")


def close_matches(value: object, choices: Iterable[object], n: int = 3,
                  cutoff: float = 0.6) -> list[str]:
    """The valid names closest to ``value``, best first (empty when none is close).

    Parameters
    ----------
    value : object
        What the user typed; anything but a string has no matches.
    choices : iterable
        The valid names (each turned into a string).
    n : int
        At most this many matches.
    cutoff : float
        Similarity threshold in [0, 1] (:class:`difflib.SequenceMatcher`'s ratio).

    Returns
    -------
    list of str
        Valid names; empty when ``value`` is itself one of them.

    Examples
    --------
    >>> close_matches("astr", ["bfs", "dijkstra", "astar", "jps"])
    ['astar']
    >>> close_matches("DStarLite", ["lpastar", "dstar-lite"])
    ['dstar-lite']
    >>> close_matches("pure", ["dwa", "pure-pursuit"])
    ['pure-pursuit']
    >>> close_matches("rocket", ["dwa", "vfh"])
    []
    """
    if not isinstance(value, str):
        return []
    options = list(dict.fromkeys(str(c) for c in choices))
    if value in options:
        return []
    key = _key(value)
    if not key:
        return []
    by_key: dict[str, str] = {}
    for c in options:
        by_key.setdefault(_key(c), c)
    if key in by_key:
        return [by_key[key]]
    found: list[str] = []
    if len(key) >= 3:
        found = [c for k, c in by_key.items() if k.startswith(key)]
    scored = []
    for k, c in by_key.items():
        m = difflib.SequenceMatcher(None, key, k)
        if m.real_quick_ratio() >= cutoff and m.quick_ratio() >= cutoff:
            score = m.ratio()
            if score >= cutoff:
                scored.append((score, c))
    scored.sort(key=lambda sc: -sc[0])
    # the clear favourite alone: a close second only when it is about as close
    found += [c for score, c in scored
              if score >= scored[0][0] - 0.1 and c not in found]
    return found[:n]


def did_you_mean(value: object, choices: Iterable[object]) -> str:
    """``"did you mean 'astar'?"``, or ``""`` when no valid name is close to ``value``.

    Examples
    --------
    >>> did_you_mean("euclidian", ["zero", "manhattan", "octile", "euclidean"])
    "did you mean 'euclidean'?"
    >>> did_you_mean("rrt-str", ["rrt", "rrt-star", "prm"])
    "did you mean 'rrt-star'?"
    >>> did_you_mean("lpa", ["lpastar", "lpa-star-lite"])
    "did you mean 'lpastar' or 'lpa-star-lite'?"
    >>> did_you_mean("xyz", ["astar"])
    ''
    """
    hits = [repr(h) for h in close_matches(value, choices)]
    if not hits:
        return ""
    if len(hits) == 1:
        return f"did you mean {hits[0]}?"
    return f"did you mean {', '.join(hits[:-1])} or {hits[-1]}?"


def with_suggestion(message: str, value: object, choices: Iterable[object]) -> str:
    """``message``, then ``"; did you mean ...?"`` when a valid name is close to ``value``.

    Examples
    --------
    >>> with_suggestion("--replanner: got 'dstarlite'", "dstarlite", ["scratch", "dstar-lite"])
    "--replanner: got 'dstarlite'; did you mean 'dstar-lite'?"
    >>> with_suggestion("--replanner: got 'x'", "x", ["scratch", "dstar-lite"])
    "--replanner: got 'x'"
    """
    hint = did_you_mean(value, choices)
    return f"{message.rstrip('.')}; {hint}" if hint else message


def unknown_name(what: str, value: object, choices: Iterable[object]) -> str:
    """The message of an unknown name: the valid names, and the closest ones.

    Examples
    --------
    >>> unknown_name("algorithm", "dijsktra", ["bfs", "dijkstra", "astar"])
    "unknown algorithm 'dijsktra'; choose one of bfs, dijkstra, astar; did you mean 'dijkstra'?"
    """
    names = [str(c) for c in choices]
    return with_suggestion(f"unknown {what} {value!r}; choose one of {', '.join(names)}",
                           value, names)
