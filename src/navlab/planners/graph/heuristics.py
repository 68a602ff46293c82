"""Grid distance heuristics and when each one is admissible.

For offsets ``dx, dy`` between a cell and the goal:

=========  ==============================================  ==========================
name       value                                           admissible when
=========  ==============================================  ==========================
zero       0                                               always (Dijkstra)
manhattan  dx + dy                                         4-connected, or diagonal >= 2
chebyshev  max(dx, dy)                                     always (diagonal >= 1)
octile     dx + dy + (min(d, 2) - 2) min(dx, dy)           always: the exact 8-connected
                                                           free-space distance
euclidean  sqrt(dx^2 + dy^2)                               4-connected, or diagonal >= sqrt 2
=========  ==============================================  ==========================

``auto`` (the planners' default) picks the exact obstacle-free distance of the move
model: manhattan on 4-connected grids, octile on 8-connected ones.
``d`` is the diagonal step cost. With ``d = sqrt 2`` octile is the familiar
``max + (sqrt 2 - 1) min``; with ``d = 1`` it equals chebyshev. Cell costs are at
least 1 and so never break admissibility. All five are consistent whenever they are
admissible here (they are the free-space distance of a move set that contains ours,
or a norm bounded by it), so A* never needs to reopen a closed node.
"""

from __future__ import annotations

import math

from navlab.core.errors import InvalidOption
from navlab.core.problem import SQRT2, MoveModel
from navlab.core.suggest import unknown_name

__all__ = [
    "HEURISTICS",
    "diag_coefficient",
    "heuristic_code",
    "heuristic_distance",
    "is_admissible",
    "resolve_heuristic",
]

#: Heuristic names and their codes in the kernels (``_core.H_*``; written out here so
#: that checking a name loads no kernel; a test checks that the two agree).
HEURISTICS: dict[str, int] = {
    "zero": 0,
    "manhattan": 1,
    "chebyshev": 2,
    "octile": 3,
    "euclidean": 4,
}


def resolve_heuristic(name: str, moves: MoveModel) -> str:
    """Replace ``"auto"`` by the exact free-space distance of ``moves``.

    Examples
    --------
    >>> resolve_heuristic("auto", MoveModel(connectivity=4)), resolve_heuristic("auto", MoveModel())
    ('manhattan', 'octile')
    """
    if name == "auto":
        return "manhattan" if moves.connectivity == 4 else "octile"
    heuristic_code(name)
    return name


def heuristic_code(name: str) -> int:
    """The kernel code of a heuristic name; :class:`InvalidOption` for unknown names.

    Examples
    --------
    >>> heuristic_code("euclidian")
    Traceback (most recent call last):
    ...
    navlab.core.errors.InvalidOption: unknown heuristic 'euclidian'; ...; did you mean 'euclidean'?
    """
    try:
        return HEURISTICS[name]
    except (KeyError, TypeError):  # TypeError: not even hashable (a list, say)
        raise InvalidOption(unknown_name("heuristic", name, ["auto", *HEURISTICS])) from None


def diag_coefficient(moves: MoveModel) -> float:
    """The ``min(d, 2) - 2`` coefficient of octile for this move model."""
    return min(moves.diagonal_cost, 2.0) - 2.0


def heuristic_distance(name: str, dx: int, dy: int, moves: MoveModel = MoveModel()) -> float:
    """Python value of a heuristic (the compiled kernels use the same formula).

    Examples
    --------
    >>> round(heuristic_distance("octile", 3, 1), 6)   # 2 straight + 1 diagonal
    3.414214
    >>> heuristic_distance("octile", 3, 1, MoveModel(diagonal_cost=1.0))
    3.0
    """
    from navlab.planners.graph import _core

    return float(_core.heuristic(heuristic_code(name), abs(dy), abs(dx), diag_coefficient(moves)))


def is_admissible(name: str, moves: MoveModel) -> bool:
    """Whether heuristic ``name`` never overestimates the cost under ``moves``.

    Examples
    --------
    >>> is_admissible("manhattan", MoveModel(connectivity=8))
    False
    >>> is_admissible("euclidean", MoveModel(diagonal_cost=1.0))
    False
    >>> is_admissible("octile", MoveModel(diagonal_cost=1.0))
    True
    """
    name = resolve_heuristic(name, moves)
    d = moves.diagonal_cost
    if name in ("zero", "chebyshev", "octile"):
        return True
    if name == "manhattan":
        return moves.connectivity == 4 or d >= 2.0
    return moves.connectivity == 4 or d >= SQRT2 - 1e-12 or math.isclose(d, SQRT2)
