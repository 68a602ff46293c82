"""The registry's static table of built-in planners agrees with what the modules
register, and looking a planner up loads only its own module."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from navlab.core.errors import UnknownAlgorithm
from navlab.planners import registry


def test_each_builtin_module_registers_exactly_the_names_listed_for_it():
    by_module: dict[str, list[str]] = {}
    for spec in registry.specs():
        by_module.setdefault(spec.func.__module__, []).append(spec.name)
    assert by_module == {m: list(n) for m, n in registry.BUILTIN.items()}
    assert registry.known_names() == registry.names()


def _fresh(code: str) -> dict:
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout
    return json.loads(out)


def test_get_imports_one_planner_module_and_a_wrong_name_imports_none():
    code = """if True:
        import json, sys
        from navlab.planners import registry
        from navlab.core.errors import UnknownAlgorithm
        try:
            registry.get("astr")
        except UnknownAlgorithm as e:
            msg = str(e)
        before = sorted(m for m in registry.BUILTIN if m in sys.modules)
        registry.get("astar")
        after = sorted(m for m in registry.BUILTIN if m in sys.modules)
        print(json.dumps({"msg": msg, "before": before, "after": after,
                          "numba": "numba" in sys.modules}))
    """
    d = _fresh(code)
    assert "did you mean 'astar'" in d["msg"] and d["before"] == []
    assert d["after"] == ["navlab.planners.graph.best_first"]


def test_an_unknown_name_is_refused_by_name():
    with pytest.raises(UnknownAlgorithm, match="unknown algorithm 'zzz'"):
        registry.get("zzz")


def test_heuristic_codes_written_out_agree_with_the_kernels():
    from navlab.planners.graph import _core
    from navlab.planners.graph.heuristics import HEURISTICS

    assert HEURISTICS == {"zero": _core.H_ZERO, "manhattan": _core.H_MANHATTAN,
                          "chebyshev": _core.H_CHEBYSHEV, "octile": _core.H_OCTILE,
                          "euclidean": _core.H_EUCLIDEAN}
