"""Planner options: the move model and each planner's own options, split and checked once.

:func:`split_options` is the one place where ``navlab.plan``'s keyword options are
divided into the move model (``connectivity``, ``diagonal_cost``, ``corner_cutting``)
and the planner's own options, with unknown names refused and ignored ones noted. Both
:func:`navlab.plan` and :class:`navlab.Planner` use it.
"""

from __future__ import annotations

from typing import Any

from navlab.core.errors import InvalidOption
from navlab.core.problem import SQRT2, MoveModel
from navlab.core.suggest import did_you_mean
from navlab.planners import registry

__all__ = ["MOVE_OPTIONS", "planner_options", "split_options"]

MOVE_OPTIONS = ("connectivity", "diagonal_cost", "corner_cutting")


_OPTIONS_CACHE: dict[int, frozenset[str]] = {}
_DEFAULT_MOVES = MoveModel()


def planner_options() -> set[str]:
    """Every option name that some registered planner takes."""
    specs = list(registry.specs())
    known = _OPTIONS_CACHE.get(len(specs))
    if known is None:  # computed once per set of registered planners
        _OPTIONS_CACHE.clear()
        known = _OPTIONS_CACHE[len(specs)] = frozenset(
            name for spec in specs for name in spec.options)
    return set(known)


_SPLIT_CACHE: dict[Any, tuple[registry.PlannerSpec, MoveModel, dict[str, Any],
                              tuple[str, ...]]] = {}


def split_options(
    algorithm: str, options: dict[str, Any], *, strict: bool
) -> tuple[registry.PlannerSpec, MoveModel, dict[str, Any], tuple[str, ...]]:
    """The planner's spec, the move model, the options it takes and notes on the rest.

    Parameters
    ----------
    algorithm : str
        A registered planner's name.
    options : dict
        ``navlab.plan``'s keyword options (consumed: the move options are popped).
    strict : bool
        Note the options that this planner does not take (``navlab.plan`` does;
        ``compare`` passes one set of options to many planners and does not).

    Returns
    -------
    tuple
        ``(spec, moves, taken, notes)``.

    Raises
    ------
    UnknownAlgorithm
        ``algorithm`` is not registered.
    InvalidOption
        An option that no planner takes.
    """
    spec = registry.get(algorithm)
    if not options:  # the common call: default moves, the planner's own defaults
        return spec, _DEFAULT_MOVES, {}, ()
    # repeated queries repeat their options: parse each set once (when hashable)
    try:
        # the value's type is part of the key: 1, 1.0 and True hash alike, but only
        # some of them are valid values
        key: Any = (algorithm, strict,
                    frozenset((k, type(v), v) for k, v in options.items()))
        hit = _SPLIT_CACHE.get(key)
    except TypeError:
        key, hit = None, None
    if hit is not None and hit[0] is spec:
        return hit[0], hit[1], dict(hit[2]), hit[3]
    out = _split_uncached(spec, algorithm, options, strict=strict)
    if key is not None:
        if len(_SPLIT_CACHE) > 512:
            _SPLIT_CACHE.clear()
        _SPLIT_CACHE[key] = (out[0], out[1], dict(out[2]), out[3])
    return out


def _split_uncached(
    spec: registry.PlannerSpec, algorithm: str, options: dict[str, Any], *, strict: bool
) -> tuple[registry.PlannerSpec, MoveModel, dict[str, Any], tuple[str, ...]]:
    moves = MoveModel(
        connectivity=options.pop("connectivity", 8),
        diagonal_cost=options.pop("diagonal_cost", SQRT2),
        corner_cutting=options.pop("corner_cutting", False),
    )
    known = planner_options()
    unknown = sorted(set(options) - known)
    if unknown:
        every = known | set(MOVE_OPTIONS)
        own = sorted(set(spec.options) | set(MOVE_OPTIONS))
        hint = "; ".join(h for h in (did_you_mean(u, own) or did_you_mean(u, every)
                                     for u in unknown) if h)
        raise InvalidOption(
            f"unknown option(s) {', '.join(unknown)}; {algorithm} takes "
            f"{', '.join(own)}" + (f"; {hint}" if hint else "")
        )
    taken = {k: v for k, v in options.items() if k in spec.options}
    ignored = sorted(k for k in options if k not in spec.options)
    notes: tuple[str, ...] = ()
    if ignored and strict:
        notes = (f"{algorithm} takes no {', '.join(ignored)} (ignored)",)
    return spec, moves, taken, notes
