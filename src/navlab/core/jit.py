"""numba's on-disk cache, in a directory keyed by the sources of every navlab kernel.

numba checks a cached kernel against the file that holds it and no other: a kernel
that calls (or inlines) a kernel of another file keeps its cached machine code when
that other file changes, and runs the old callee (issue 24). Here the whole cache
moves instead: importing this module points ``numba.config.CACHE_DIR`` at a
directory named by a hash of every kernel file of the package (the ``.py`` files
that import numba, or ``njit`` from this module), numba's version and Python's, so
an edit to any kernel file starts an empty cache and a stale kernel cannot be
loaded. Kernel files import :func:`njit` from here, never from numba, so the
directory is set before their first kernel is decorated (numba fixes a cached
kernel's directory when it is decorated: ``UserProvidedCacheLocator`` in
``numba/core/caching.py`` reads ``config.CACHE_DIR`` then).

The directory is ``<NUMBA_CACHE_DIR>/navlab-<hash16>`` when the user set
``NUMBA_CACHE_DIR``, else ``<XDG_CACHE_HOME or ~/.cache>/navlab/numba/<hash16>``;
one under the temporary directory if that cannot be written, and no disk cache at
all (kernels compiled in memory) if nothing can. Older hash directories beside it
are removed, the newest :data:`KEEP` kept. Beside them, a small list of the package's
files without kernels (by inode, size and times, as git's index trusts files) spares
the next process reading those again: the import costs about 3 ms, 5 ms when every
file is read. The module imports only the standard library and numba: it is the
lowest layer of navlab.

Examples
--------
>>> from navlab.core import jit
>>> len(jit.source_hash())
32
>>> jit.cache_dir() is None or jit.source_hash()[:16] in jit.cache_dir()
True
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import re
import shutil
import stat
import sys
import tempfile
import time
from collections.abc import Mapping
from typing import Any

import numba
import numba.core.config
from numba.core import types as _types
from numba.core.dispatcher import Dispatcher

# numba sets its settings with globals().update(): typed Any, or mypy sees none of them.
_config: Any = numba.core.config

__all__ = ["KEEP", "KEEP_LISTS", "MIN_AGE", "PACKAGE_ROOT", "cache_dir", "kernel_files", "njit",
           "source_hash"]

#: The navlab package directory this module belongs to (the tree that is hashed).
PACKAGE_ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

#: How many hash directories a cache root keeps (the one in use among them).
KEEP = 3

#: How many lists of the files without kernels a cache root keeps (one per package path).
KEEP_LISTS = 8

#: A hash directory younger than this (seconds since it was last used) is never removed:
#: another process may still be compiling into it.
MIN_AGE = 600.0

# A top-level import of numba, or of njit from this module (absolute or relative, on one
# line or in parentheses): the mark of a file that holds compiled kernels.
_KERNEL_IMPORT = re.compile(
    rb"^(?:import[ \t]+numba\b|from[ \t]+numba\b"
    rb"|from[ \t]+(?:navlab\.core\.jit|\.+(?:core\.)?jit)[ \t]+import[ \t]+(?:\([^)]*|[^\n]*)"
    rb"\bnjit\b)",
    re.MULTILINE,
)

# A file changed this recently (ns) is not listed as without kernels: it may change again
# within the same tick of the file system's clock and keep its signature ("racy git").
_RACY_NS = 3_000_000_000


def _names(prefix: str, suffix: str = "") -> re.Pattern[str]:
    """The names of navlab's entries in a cache root: ``prefix`` + 16 hex digits + ``suffix``."""
    return re.compile(re.escape(prefix) + "[0-9a-f]{16}" + re.escape(suffix))


def _signature(st: os.stat_result) -> list[int]:
    """What git's index trusts a file by: inode, size, modification and change times."""
    return [st.st_ino, st.st_size, st.st_mtime_ns, st.st_ctime_ns]


def _scan(root: str, plain: Mapping[str, Any] | None = None,
          ) -> tuple[list[tuple[str, bytes]], dict[str, list[int]]]:
    """Every kernel file under ``root``, and the signature of every other ``.py`` file.

    Returns the kernel files as (path relative to ``root`` with ``/``, contents), sorted,
    and the files without kernels as {path: :func:`_signature`} (only when ``plain`` is
    given). A file that ``plain`` lists with its current signature is known to hold no
    kernels and is not read: reading and searching every file of the package is most
    of the cost of this module's import. Kernel files are always read, and hashed whole.
    """
    found: list[tuple[str, bytes]] = []
    seen: dict[str, list[int]] = {}
    racy = time.time_ns() - _RACY_NS
    stack = [("", root)]
    while stack:
        rel, path = stack.pop()
        try:
            entries = list(os.scandir(path))
        except OSError:
            continue
        for entry in entries:
            name = entry.name
            if name.startswith(".") or name == "__pycache__":
                continue
            if name.endswith(".py"):
                relname = rel + name
                try:
                    sig = None
                    if plain is not None:  # the signature first, then the contents
                        sig = _signature(entry.stat())
                        if plain.get(relname) == sig:
                            seen[relname] = sig
                            continue
                    with open(entry.path, "rb", buffering=0) as f:
                        data = f.readall()
                except OSError:
                    continue
                if (b"numba" in data or b"njit" in data) and _KERNEL_IMPORT.search(data):
                    found.append((relname, data))
                elif sig is not None and max(sig[2], sig[3]) < racy:
                    seen[relname] = sig
            elif entry.is_dir():
                stack.append((rel + name + "/", entry.path))
    found.sort()
    return found, seen


def kernel_files(root: str | os.PathLike[str] | None = None) -> list[str]:
    """The kernel files whose sources key the cache, relative to ``root``.

    Parameters
    ----------
    root : str or os.PathLike, optional
        The package directory to scan; navlab's own (:data:`PACKAGE_ROOT`) by default.

    Returns
    -------
    list of str
        Sorted paths relative to ``root``, with ``/`` separators: the ``.py`` files
        that import numba, or ``njit`` from ``navlab.core.jit``, at top level.

    Examples
    --------
    >>> "core/jit.py" in kernel_files()
    True
    """
    return [rel for rel, _ in _scan(os.fspath(PACKAGE_ROOT if root is None else root))[0]]


def _digest(found: list[tuple[str, bytes]]) -> str:
    h = hashlib.sha256()
    h.update(f"numba {numba.__version__}\0python {sys.version}\0".encode())
    for rel, data in found:
        h.update(rel.encode())
        h.update(b"\0%d\0" % len(data))
        h.update(data)
    return h.hexdigest()[:32]


def source_hash(root: str | os.PathLike[str] | None = None) -> str:
    """The key of the cache: a hash of the kernel files, numba's version and Python's.

    Parameters
    ----------
    root : str or os.PathLike, optional
        A package directory to hash now (every file read, no list of files kept). By
        default, navlab's own as it was when this module was imported: the key of the
        cache directory in use.

    Returns
    -------
    str
        32 hexadecimal digits (of SHA-256 over each kernel file's relative path and
        contents, in sorted order); the cache directory is named by the first 16.

    Examples
    --------
    >>> len(source_hash())
    32
    """
    return _SOURCE_HASH if root is None else _digest(_scan(os.fspath(root))[0])


def _usable(path: str) -> bool:
    """Whether ``path`` is (now) a directory this process can write files in."""
    try:
        os.makedirs(path, exist_ok=True)
        tempfile.TemporaryFile(dir=path).close()  # numba's own check
    except OSError:
        return False
    return True


def _private_tmp_root() -> str | None:
    """A directory under the temporary directory that only this user can write, or None."""
    uid = os.getuid() if hasattr(os, "getuid") else None
    path = os.path.join(tempfile.gettempdir(), f"navlab-numba-{uid if uid is not None else 'u'}")
    try:
        os.makedirs(path, mode=0o700, exist_ok=True)
        st = os.lstat(path)
    except OSError:
        return None
    if uid is None:  # not POSIX: the temporary directory is the user's own
        return path if stat.S_ISDIR(st.st_mode) else None
    # Not somebody else's, nor writable by others: cache files are pickles, loaded as code.
    ours = stat.S_ISDIR(st.st_mode) and st.st_uid == uid and not st.st_mode & 0o022
    return path if ours else None


def _prune(root: str, names: re.Pattern[str], current: str, keep: int = KEEP,
           min_age: float = MIN_AGE, dirs: bool = True) -> list[str]:
    """Remove the directories (or files) of ``root`` named by ``names`` but the newest ``keep``.

    ``current`` (a name) is always kept and counts among the ``keep``, an entry used in
    the last ``min_age`` seconds is kept too, and symbolic links are never followed.
    Returns the names removed; errors are ignored.
    """
    try:
        with os.scandir(root) as it:
            entries = [e for e in it if e.name != current and names.fullmatch(e.name)
                       and (e.is_dir if dirs else e.is_file)(follow_symlinks=False)]
        aged = sorted(((e.stat(follow_symlinks=False).st_mtime, e.name) for e in entries),
                      reverse=True)
    except OSError:
        return []
    now = time.time()
    removed = []
    for mtime, name in aged[max(keep - 1, 0):]:
        if now - mtime < min_age:
            continue
        if dirs:
            shutil.rmtree(os.path.join(root, name), ignore_errors=True)
        else:
            with contextlib.suppress(OSError):
                os.remove(os.path.join(root, name))
        removed.append(name)
    return removed


def _cache_root(environ: Mapping[str, str]) -> tuple[str, str]:
    """Where navlab's cache directories go, and the prefix of their names there."""
    user = environ.get("NUMBA_CACHE_DIR", "").strip()
    if user:
        return os.path.abspath(user), "navlab-"
    xdg = environ.get("XDG_CACHE_HOME", "").strip()
    base = xdg if os.path.isabs(xdg) else os.path.join(os.path.expanduser("~"), ".cache")
    return os.path.join(base, "navlab", "numba"), ""


def _locate(hash16: str, environ: Mapping[str, str]) -> str | None:
    """Pick (and create) the cache directory for ``hash16``; prune its old siblings."""
    root, prefix = _cache_root(environ)
    path = os.path.join(root, prefix + hash16)
    if not _usable(path):
        tmp = _private_tmp_root()
        if tmp is None:
            return None
        root, prefix = tmp, ""
        path = os.path.join(root, hash16)
        if not _usable(path):
            return None
    with contextlib.suppress(OSError):
        os.utime(path)  # in use: the newest of its siblings
    _prune(root, _names(prefix), prefix + hash16)
    return path


def _memo_path(root: str, environ: Mapping[str, str]) -> tuple[str, re.Pattern[str]]:
    """The file listing the files of ``root`` without kernels, and its siblings' names."""
    croot, prefix = _cache_root(environ)
    tag = hashlib.sha256(os.path.abspath(root).encode()).hexdigest()[:16]
    return os.path.join(croot, f"{prefix}files-{tag}.json"), _names(prefix + "files-", ".json")


def _load_memo(path: str, root: str) -> dict[str, Any]:
    try:
        with open(path, "rb") as f:
            memo = json.loads(f.read())
        if memo["root"] == os.path.abspath(root) and isinstance(memo["plain"], dict):
            return memo["plain"]
    except (OSError, ValueError, TypeError, KeyError):
        pass
    return {}


def _save_memo(path: str, root: str, plain: dict[str, list[int]]) -> None:
    tmp = None
    try:
        fd, tmp = tempfile.mkstemp(dir=os.path.dirname(path), prefix=".files-", suffix=".tmp")
        with os.fdopen(fd, "w") as f:
            json.dump({"root": os.path.abspath(root), "plain": plain}, f)
        os.replace(tmp, path)
    except OSError:
        if tmp is not None:
            with contextlib.suppress(OSError):
                os.remove(tmp)


def cache_dir() -> str | None:
    """The directory numba caches navlab's kernels in, for this process.

    Returns
    -------
    str or None
        An absolute path, or None when no directory could be written (the kernels are
        then compiled in memory, in every process).

    Examples
    --------
    >>> d = cache_dir()
    >>> d is None or os.path.isdir(d)
    True
    """
    return _CACHE_DIR


def njit(*args: Any, **kwargs: Any) -> Any:
    """:func:`numba.njit`, with ``cache=True`` kept in navlab's cache directory.

    Use it exactly like numba's (``@njit``, ``@njit(cache=True, ...)``,
    ``njit(signature, ...)``). Before each decoration it puts ``numba.config.CACHE_DIR``
    back to :func:`cache_dir`: numba re-reads its settings from the environment when a
    ``NUMBA_*`` variable changes and would otherwise set the directory back to the
    user's (or to none: the ``__pycache__`` beside the file, which goes stale). Without
    a writable directory ``cache`` is dropped.

    Parameters
    ----------
    *args, **kwargs
        As for :func:`numba.njit`.

    Returns
    -------
    Any
        What :func:`numba.njit` returns: a dispatcher, or a decorator that makes one.

    Examples
    --------
    >>> @njit
    ... def twice(x):
    ...     return 2 * x
    >>> twice(21)
    42
    """
    if _CACHE_DIR is None:
        kwargs.pop("cache", None)
    elif _config.CACHE_DIR != _CACHE_DIR:
        _config.CACHE_DIR = _CACHE_DIR
    made = numba.njit(*args, **kwargs)
    if isinstance(made, Dispatcher):
        return _plain_calls(made)
    return lambda func: _plain_calls(made(func))


def _plain_calls(dispatcher: Any) -> Any:
    """Compile a kernel called from another kernel for its arguments' plain types.

    numba types a constant argument of a call in compiled code as a Literal type
    (``Literal[bool](False)``, ``Literal[int](0)``) and compiles the callee once more for
    each such signature: the same kernel called from Python and from two other kernels
    compiled three times, seconds each for the large ones (JPS's search: three, 24 s of
    a cold ``navlab warmup``). navlab's kernels never dispatch on a literal value, so the
    call is typed with the plain types (``bool``, ``int64``) and meets the
    specialisation that calls from Python compile. A test counts the specialisations
    after a warm-up.
    """
    if not isinstance(dispatcher, Dispatcher):
        return dispatcher
    plain = dispatcher.get_call_template

    def get_call_template(args: Any, kws: Any) -> Any:
        return plain(tuple(_types.unliteral(a) for a in args),
                     {k: _types.unliteral(v) for k, v in kws.items()})

    dispatcher.get_call_template = get_call_template  # type: ignore[method-assign]
    return dispatcher


def _configure(root: str, environ: Mapping[str, str]) -> tuple[str, str | None]:
    """Hash the kernel files under ``root`` and point numba's cache at their directory.

    Returns the hash and the directory (None, and numba's setting left alone, when no
    directory can be written). The files of ``root`` known to hold no kernels are kept
    in a small file beside the cache directories, so that the next import reads only
    the kernel files (and any file changed since).
    """
    memo, memo_names = _memo_path(root, environ)
    known = _load_memo(memo, root)
    found, plain = _scan(root, known)
    key = _digest(found)
    path = _locate(key[:16], environ)
    if path is not None:
        _config.CACHE_DIR = path
        if os.path.dirname(path) == os.path.dirname(memo):  # not the temporary fallback
            if plain != known:
                _save_memo(memo, root, plain)
            else:
                with contextlib.suppress(OSError):
                    os.utime(memo)
            _prune(os.path.dirname(memo), memo_names, os.path.basename(memo),
                   keep=KEEP_LISTS, dirs=False)
    return key, path


_SOURCE_HASH, _CACHE_DIR = _configure(PACKAGE_ROOT, os.environ)
