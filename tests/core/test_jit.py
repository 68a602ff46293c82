"""navlab.core.jit: numba's cache keyed by the sources of every kernel file (issue 24)."""

from __future__ import annotations

import ast
import json
import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numba
from numba.core import config

from navlab.core import jit

ROOT = Path(jit.PACKAGE_ROOT)


def copy_tree(dst: Path) -> Path:
    """The package's .py files (its whole tree of them) under dst/navlab."""
    def ignore(d: str, names: list[str]) -> list[str]:
        return [n for n in names
                if n == "__pycache__" or (not n.endswith(".py") and not os.path.isdir(os.path.join(d, n)))]
    return Path(shutil.copytree(ROOT, dst / "navlab", ignore=ignore))


# --- (a) the key ---------------------------------------------------------------------

def test_kernel_files_are_the_files_that_import_numba_or_njit():
    files = jit.kernel_files()
    assert "core/jit.py" in files
    assert "planners/graph/_core.py" in files and "planners/graph/_batch.py" in files
    assert "core/grid.py" not in files and "cli/app.py" not in files
    assert files == sorted(files)


def test_source_hash_follows_every_kernel_file_and_nothing_else(tmp_path):
    tree = copy_tree(tmp_path)
    h0 = jit.source_hash(tree)
    assert re.fullmatch(r"[0-9a-f]{32}", h0)
    assert h0 == jit.source_hash(ROOT) == jit.source_hash(str(tree))  # not the location
    kernels = jit.kernel_files(tree)
    assert len(kernels) >= 10
    for rel in kernels:  # any edit of any kernel file moves the key ...
        p = tree / rel
        text = p.read_bytes()
        p.write_bytes(text + b"\n# an edit\n")
        assert jit.source_hash(tree) != h0, rel
        p.write_bytes(text)
    assert jit.source_hash(tree) == h0
    others = [p for p in tree.rglob("*.py") if p.relative_to(tree).as_posix() not in kernels]
    assert len(others) > 20
    for p in others:  # ... and no edit of a file without kernels does
        p.write_bytes(p.read_bytes() + b"\nX = 1  # an edit\n")
    (tree / "core" / "new_plain.py").write_text("import math\n")
    assert jit.source_hash(tree) == h0
    (tree / "core" / "new_kernels.py").write_text("from navlab.core.jit import njit\n")
    assert jit.source_hash(tree) != h0  # a new kernel file
    (tree / "core" / "new_kernels.py").unlink()
    assert jit.source_hash(tree) == h0
    (tree / "mdp" / "_kernels.py").rename(tree / "mdp" / "_kernels2.py")
    assert jit.source_hash(tree) != h0  # the paths count, not only the contents


def test_source_hash_includes_the_numba_and_python_versions(tmp_path, monkeypatch):
    (tmp_path / "k.py").write_text("import numba\n")
    h0 = jit.source_hash(tmp_path)
    monkeypatch.setattr(numba, "__version__", "0.0.1")
    h1 = jit.source_hash(tmp_path)
    monkeypatch.setattr(sys, "version", "2.7.18")
    assert len({h0, h1, jit.source_hash(tmp_path)}) == 3


def test_the_process_uses_the_hash_directory():
    d = jit.cache_dir()
    assert d is not None and os.path.isdir(d)
    assert os.path.basename(d).endswith(jit.source_hash()[:16])
    from navlab.planners.graph import _core
    assert _core.heap_pop._cache.cache_path.startswith(d)  # where numba really caches


# --- where -----------------------------------------------------------------------------

H16 = "0123456789abcdef"


def test_locate_under_numba_cache_dir_xdg_or_home(tmp_path, monkeypatch):
    env = {"NUMBA_CACHE_DIR": str(tmp_path / "u"), "XDG_CACHE_HOME": str(tmp_path / "x")}
    assert jit._locate(H16, env) == str(tmp_path / "u" / f"navlab-{H16}")
    assert jit._locate(H16, {"XDG_CACHE_HOME": str(tmp_path / "x")}) == \
        str(tmp_path / "x" / "navlab" / "numba" / H16)
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    for env in ({}, {"XDG_CACHE_HOME": "relative/ignored", "NUMBA_CACHE_DIR": " "}):
        assert jit._locate(H16, env) == str(tmp_path / "home" / ".cache" / "navlab" / "numba" / H16)
    assert (tmp_path / "home" / ".cache" / "navlab" / "numba" / H16).is_dir()


def test_an_unwritable_cache_falls_back_to_the_temporary_directory(tmp_path, monkeypatch):
    (tmp_path / "file").write_text("a file, not a directory: nothing can be made under it")
    monkeypatch.setattr("tempfile.tempdir", str(tmp_path / "tmp"))
    (tmp_path / "tmp").mkdir()
    for env in ({"NUMBA_CACHE_DIR": str(tmp_path / "file" / "nc")},
                {"XDG_CACHE_HOME": str(tmp_path / "file" / "xdg")}):
        got = jit._locate(H16, env)
        assert got is not None and Path(got).parent.parent == tmp_path / "tmp"
        assert Path(got).name == H16 and Path(got).is_dir()
    if hasattr(os, "getuid"):  # a fallback others can write in is refused (caches are pickles)
        shared = Path(jit._private_tmp_root())
        shared.chmod(0o777)
        assert jit._private_tmp_root() is None
        shared.chmod(0o700)
    monkeypatch.setattr("tempfile.tempdir", str(tmp_path / "file"))  # nothing writable at all
    assert jit._locate(H16, {"XDG_CACHE_HOME": str(tmp_path / "file" / "xdg")}) is None


def _hash_dirs(root: Path, names: list[str], age: float) -> None:
    for i, name in enumerate(names):
        (root / name).mkdir(parents=True)
        t = time.time() - age - i * 60
        os.utime(root / name, (t, t))


def test_prune_keeps_the_newest_three_of_its_own_directories(tmp_path):
    names = [f"{i:016x}" for i in range(1, 6)]  # newest first
    _hash_dirs(tmp_path, names, age=3600)
    (tmp_path / "not-a-hash").mkdir()
    (tmp_path / "0000000000000abc").write_text("a file")
    removed = jit._prune(str(tmp_path), jit._names(""), current="f" * 16)
    assert sorted(removed) == names[2:]
    assert {p.name for p in tmp_path.iterdir()} == {"0000000000000abc", *names[:2], "not-a-hash"}


def test_prune_under_numba_cache_dir_touches_only_navlab_entries(tmp_path):
    ours = [f"navlab-{i:016x}" for i in range(1, 6)]
    theirs = [f"{i:016x}" for i in range(1, 6)] + ["other-0123456789abcdef", "navlab-x"]
    _hash_dirs(tmp_path, ours + theirs, age=3600)
    removed = jit._prune(str(tmp_path), jit._names("navlab-"), current=ours[0])
    assert sorted(removed) == ours[3:]
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(ours[:3] + theirs)


def test_prune_spares_a_directory_used_recently(tmp_path):
    recent = [f"{i:016x}" for i in range(1, 4)]
    old = [f"{i:016x}" for i in range(4, 6)]
    _hash_dirs(tmp_path, recent, age=0)  # in use by other processes, minutes ago at most
    _hash_dirs(tmp_path, old, age=3600)
    removed = jit._prune(str(tmp_path), jit._names(""), current="f" * 16)
    assert sorted(removed) == old
    assert sorted(p.name for p in tmp_path.iterdir()) == recent


def test_prune_removes_old_lists_of_files_and_follows_no_link(tmp_path):
    lists = [f"files-{i:016x}.json" for i in range(1, 6)]
    for i, name in enumerate(lists):
        (tmp_path / name).write_text("{}")
        t = time.time() - 3600 - i * 60
        os.utime(tmp_path / name, (t, t))
    (tmp_path / "elsewhere").mkdir()
    (tmp_path / "files-00000000000000ff.json").symlink_to(tmp_path / "elsewhere")
    (tmp_path / "files-00000000000000aa.json").mkdir()  # not a file: not a list
    removed = jit._prune(str(tmp_path), jit._names("files-", ".json"), lists[0], keep=2, dirs=False)
    assert sorted(removed) == lists[2:]
    assert {p.name for p in tmp_path.iterdir()} == \
        {*lists[:2], "elsewhere", "files-00000000000000ff.json", "files-00000000000000aa.json"}


# --- the list of files without kernels ---------------------------------------------------

def test_the_list_of_plain_files_spares_reading_them_and_misses_no_change(tmp_path, monkeypatch):
    tree = copy_tree(tmp_path)
    env = {"NUMBA_CACHE_DIR": str(tmp_path / "nc")}
    monkeypatch.setattr(config, "CACHE_DIR", config.CACHE_DIR)  # _configure sets it
    monkeypatch.setattr(jit, "_RACY_NS", 0)  # the copies are new: list them all the same
    key, where = jit._configure(str(tree), env)
    assert key == jit.source_hash(tree) and where == str(tmp_path / "nc" / f"navlab-{key[:16]}")
    (memo,) = (tmp_path / "nc").glob("navlab-files-*.json")
    kernels = jit.kernel_files(tree)
    plain = json.loads(memo.read_text())["plain"]
    assert len(plain) == len(list(tree.rglob("*.py"))) - len(kernels) and not set(plain) & set(kernels)

    reads = []
    real_open = open

    def counting_open(path, *args, **kwargs):
        if str(path).endswith(".py"):
            reads.append(Path(path).relative_to(tree).as_posix())
        return real_open(path, *args, **kwargs)

    monkeypatch.setattr(jit, "open", counting_open, raising=False)
    assert jit._configure(str(tree), env) == (key, where)
    assert sorted(reads) == kernels  # only the kernel files are read again

    reads.clear()
    errors = tree / "core" / "errors.py"  # a plain file takes a kernel
    errors.write_bytes(errors.read_bytes() + b"\nimport numba\n")
    key2, _ = jit._configure(str(tree), env)
    assert key2 != key and key2 == jit.source_hash(tree)
    assert "core/errors.py" in reads and "core/errors.py" in jit.kernel_files(tree)

    memo.write_text("{not json")  # a broken list: every file read, the same key
    assert jit._configure(str(tree), env)[0] == key2


def test_a_file_changed_just_now_is_not_listed(tmp_path):
    (tmp_path / "old.py").write_text("X = 1\n")
    t = time.time() - 3600
    os.utime(tmp_path / "old.py", (t, t))
    (tmp_path / "new.py").write_text("Y = 2\n")
    (tmp_path / "k.py").write_text("import numba\n")
    found, plain = jit._scan(str(tmp_path), {})
    assert [rel for rel, _ in found] == ["k.py"]
    # old.py's change time is now too (utime sets it): neither is trusted yet
    assert plain == {}
    assert jit._scan(str(tmp_path))[1] == {}  # and nothing is listed without a list


# --- njit ------------------------------------------------------------------------------

def _double(x):
    return 2 * x


def test_njit_puts_the_cache_directory_back_before_decorating(tmp_path, monkeypatch):
    # numba resets config.CACHE_DIR from the environment whenever a NUMBA_* variable
    # changes (config.reload_config, called by every compilation).
    monkeypatch.setattr(jit, "_CACHE_DIR", str(tmp_path))
    monkeypatch.setattr(config, "CACHE_DIR", "")
    disp = jit.njit(cache=True)(_double)
    now = config.CACHE_DIR
    assert now == str(tmp_path)
    assert disp._cache.cache_path.startswith(str(tmp_path))
    assert disp(21) == 42


def test_njit_without_a_writable_directory_compiles_in_memory(monkeypatch):
    monkeypatch.setattr(jit, "_CACHE_DIR", None)
    monkeypatch.setattr(config, "CACHE_DIR", "")
    disp = jit.njit(cache=True, nogil=True)(_double)
    assert type(disp._cache).__name__ == "NullCache"  # not the stale-prone __pycache__
    assert disp(4) == 8


# --- (b) staleness, end to end ---------------------------------------------------------

A = "from numba import njit\n\n\n@njit(cache=True)\ndef f():\n    return {}\n"
B = "from numba import njit\n\nfrom tiny import a\n\n\n@njit(cache=True)\ndef g():\n    return a.f() + 1\n"

# Loads navlab/core/jit.py on its own (it needs only numba) and, with "hashed", aims
# numba's cache with it at the tiny package, as it does at navlab's own tree.
DRIVER = """
import importlib.util, os, sys
mode, jit_path, base = sys.argv[1:]
sys.path.insert(0, base)
if mode == "hashed":
    spec = importlib.util.spec_from_file_location("jit_under_test", jit_path)
    jit = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(jit)
    jit._configure(os.path.join(base, "tiny"), os.environ)
import numba
from tiny import a, b
print(b.g(), a.f(), sum(b.g.stats.cache_hits.values()), numba.config.CACHE_DIR)
"""


def _tiny(tmp_path: Path) -> Path:
    (tmp_path / "tiny").mkdir()
    (tmp_path / "tiny" / "__init__.py").write_text("")
    (tmp_path / "tiny" / "a.py").write_text(A.format(1))
    (tmp_path / "tiny" / "b.py").write_text(B)
    (tmp_path / "driver.py").write_text(DRIVER)
    return tmp_path / "tiny"


def _run(tmp_path: Path, mode: str) -> tuple[int, int, int, str]:
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "nc"))
    env.pop("NUMBA_DISABLE_JIT", None)
    out = subprocess.run([sys.executable, str(tmp_path / "driver.py"), mode,
                          str(ROOT / "core" / "jit.py"), str(tmp_path)],
                         capture_output=True, text=True, env=env, timeout=120, check=True)
    g, f, hits, where = out.stdout.split()
    return int(g), int(f), int(hits), where


def test_plain_numba_cache_serves_a_stale_caller(tmp_path):
    """The control: why the hashed directory is needed."""
    tiny = _tiny(tmp_path)
    assert _run(tmp_path, "plain")[:3] == (2, 1, 0)
    (tiny / "a.py").write_text(A.format(10))  # b.py untouched
    g, f, hits, _ = _run(tmp_path, "plain")
    assert (g, f) == (2, 10)  # f is fresh, but g still runs the old f, from the cache
    assert hits == 1


def test_hashed_cache_dir_never_serves_a_stale_caller(tmp_path):
    tiny = _tiny(tmp_path)
    g, f, hits, first = _run(tmp_path, "hashed")
    assert (g, f, hits) == (2, 1, 0)
    assert Path(first).parent == tmp_path / "nc" and Path(first).name.startswith("navlab-")
    assert _run(tmp_path, "hashed") == (2, 1, 1, first)  # unchanged: loaded from the cache
    (tiny / "a.py").write_text(A.format(10))  # b.py untouched
    g, f, hits, second = _run(tmp_path, "hashed")
    assert (g, f, hits) == (11, 10, 0)
    assert second != first and Path(first).is_dir()  # a new directory; the old one kept


# --- (c) every kernel file takes njit from navlab.core.jit -------------------------------

_NUMBA_DECORATORS = r"(?:njit|jit|generated_jit|vectorize|guvectorize|cfunc|stencil|jit_module)"
_FORBIDDEN = re.compile(
    rf"^[ \t]*from[ \t]+numba[ \t]+import[ \t]+(?:\([^)]*|[^\n]*)\b{_NUMBA_DECORATORS}\b"
    rf"|\bnumba\.{_NUMBA_DECORATORS}\b",
    re.MULTILINE,
)
_USES_NJIT = re.compile(r"^[ \t]*@njit\b|\bnjit\(", re.MULTILINE)
_IMPORTS_OURS = re.compile(r"^from navlab\.core\.jit import [^\n]*\bnjit\b", re.MULTILINE)


def _problems(rel: str, text: str, kernels: set[str]) -> list[str]:
    out = [f"{rel}: {m.group(0).strip()!r}: take njit from navlab.core.jit"
           for m in _FORBIDDEN.finditer(text)]
    if _USES_NJIT.search(text):
        if not _IMPORTS_OURS.search(text):
            out.append(f"{rel}: uses njit without `from navlab.core.jit import njit`")
        if rel not in kernels:
            out.append(f"{rel}: uses njit but is not among jit.kernel_files()")
    return out


def test_the_static_check_catches_a_numba_decorator():
    kernels = {"k.py"}
    assert _problems("k.py", "from navlab.core.jit import njit\n\n@njit(cache=True)\n", kernels) == []
    for bad in ("from numba import njit\n", "from numba import (\n    types,\n    njit,\n)\n",
                "import numba\n\n@numba.njit(cache=True)\n", "x = numba.jit(f)\n"):
        assert _problems("k.py", bad, kernels), bad
    assert _problems("k.py", "import numba\n\n@njit\n", kernels)  # njit from elsewhere
    assert _problems("x.py", "from navlab.core.jit import njit\n\n@njit\n", kernels)


def test_every_kernel_file_takes_njit_from_navlab_core_jit():
    kernels = set(jit.kernel_files())
    problems, users = [], 0
    for p in sorted(ROOT.rglob("*.py")):
        rel = p.relative_to(ROOT).as_posix()
        if rel == "core/jit.py" or "__pycache__" in rel:
            continue
        text = p.read_text(encoding="utf-8")
        users += bool(_USES_NJIT.search(text))
        problems += _problems(rel, text, kernels)
    assert problems == []
    assert users >= 10


def test_jit_imports_only_the_standard_library_and_numba():
    tree = ast.parse((ROOT / "core" / "jit.py").read_text(encoding="utf-8"))
    mods = {alias.name.split(".")[0] for node in ast.walk(tree) if isinstance(node, ast.Import)
            for alias in node.names}
    mods |= {node.module.split(".")[0] for node in ast.walk(tree)
             if isinstance(node, ast.ImportFrom) and node.module}
    assert mods <= set(sys.stdlib_module_names) | {"numba", "__future__"}, mods
