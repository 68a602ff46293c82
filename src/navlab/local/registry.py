"""The one list of local controllers (``--controller NAME``).

Like the planner registry: the command line, the navigator, the tests and the
benchmarks iterate over it, so a controller is simulated and compared the day it is
registered. A controller is a :class:`~navlab.local.base.Controller` subclass.
"""

from __future__ import annotations

import importlib
from collections.abc import Mapping
from typing import Any

from navlab.core.errors import InvalidOption
from navlab.core.suggest import unknown_name
from navlab.local.base import Controller
from navlab.robot.model import RobotSpec

__all__ = ["get", "make", "names", "register"]

_REGISTRY: dict[str, type[Controller]] = {}
_BUILTIN = ("navlab.local.dwa.planner", "navlab.local.pure_pursuit", "navlab.local.bug",
            "navlab.local.vfh", "navlab.local.nd",
            "navlab.local.potential", "navlab.local.velocity.vo",
            "navlab.local.velocity.orca")
_LOADED: list[bool] = []


def register(cls: type[Controller]) -> type[Controller]:
    """Add a controller class under its ``name`` (usable as a class decorator)."""
    if not cls.name or cls.name in _REGISTRY:
        raise ValueError(f"controller name {cls.name!r} is empty or already registered")
    _REGISTRY[cls.name] = cls
    return cls


def _load() -> None:
    if not _LOADED:
        for m in _BUILTIN:
            importlib.import_module(m)
        _LOADED.append(True)


def names() -> list[str]:
    """Registered controller names.

    Examples
    --------
    >>> names()[:2]
    ['dwa', 'pure-pursuit']
    """
    _load()
    # the built-in modules' order, whichever was imported first; then any others
    rank = {m: i for i, m in enumerate(_BUILTIN)}
    order = list(_REGISTRY)
    return sorted(order, key=lambda n: (rank.get(_REGISTRY[n].__module__, len(rank)),
                                        order.index(n)))


def get(name: str) -> type[Controller]:
    """The controller class registered as ``name``; :class:`InvalidOption` otherwise.

    The error lists the registered names and suggests the closest ones.

    Examples
    --------
    >>> get("dwaa")
    Traceback (most recent call last):
    ...
    navlab.core.errors.InvalidOption: unknown controller 'dwaa'; ...; did you mean 'dwa'?
    """
    _load()
    try:
        return _REGISTRY[name]
    except (KeyError, TypeError):  # TypeError: not even hashable (a list, say)
        raise InvalidOption(unknown_name("controller", name, names())) from None


def make(name: str, robot: RobotSpec, params: Mapping[str, Any] | None = None) -> Controller:
    """A controller of kind ``name`` for ``robot`` with ``params`` (checked)."""
    return get(name)(robot, params)
