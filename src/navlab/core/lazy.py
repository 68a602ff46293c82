"""Package namespaces that import what they name on first use (PEP 562).

``import navlab`` (and so every ``navlab`` command, ``--help`` included) must not pay
for numba, numpy or the planners' kernels before it knows what it was asked to do:
a misspelt flag should get its error in a few tenths of a second. A package lists
its public names and the module each comes from; :func:`lazy_exports` gives it the
module-level ``__getattr__`` and ``__dir__`` that import the module when the name is
first read (and keep the value, so the second read is a plain attribute).

Examples
--------
>>> import types
>>> ns = {"__name__": "demo"}
>>> ns["__getattr__"], ns["__dir__"] = lazy_exports(ns, {"sqrt": "math"})
>>> ns["__getattr__"]("sqrt")(9.0), "sqrt" in ns
(3.0, True)
>>> ns["__getattr__"]("cbrt")
Traceback (most recent call last):
...
AttributeError: module 'demo' has no attribute 'cbrt'
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping
from typing import Any

__all__ = ["lazy_exports"]


def lazy_exports(namespace: dict[str, Any], exports: Mapping[str, str]
                 ) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """``__getattr__`` and ``__dir__`` for a package that names ``exports`` lazily.

    Parameters
    ----------
    namespace : dict
        The package's ``globals()``; a name read once is stored in it.
    exports : mapping
        Public name -> the module that defines it. A name that is itself a module
        of that path (``"registry": "navlab.planners.registry"``) gives the module.
    """
    package = namespace["__name__"]

    def __getattr__(name: str) -> Any:
        module = exports.get(name)
        if module is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        mod = importlib.import_module(module)
        value = mod if module.rsplit(".", 1)[-1] == name and not hasattr(mod, name) \
            else getattr(mod, name)
        namespace[name] = value
        return value

    def __dir__() -> list[str]:
        return sorted(set(namespace) | set(exports))

    return __getattr__, __dir__
