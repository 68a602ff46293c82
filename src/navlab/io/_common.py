"""Shared plumbing of the format modules: reading files, atomic writes, character grids.

Private to :mod:`navlab.io`. Everything that touches the disk goes through
:func:`read_bytes` (which turns every ``OSError`` into a :class:`MapFormatError`) and
:func:`atomic_write` (temporary file in the target's directory, then ``os.replace``).
"""

from __future__ import annotations

import os
import secrets
from collections.abc import Mapping
from contextlib import suppress
from pathlib import Path
from typing import TypeAlias

import numpy as np
from numpy.typing import NDArray

from navlab.core.errors import InvalidOption, MapFormatError

__all__ = [
    "PathArg",
    "atomic_write",
    "char_table",
    "check_unknown_policy",
    "classify_rows",
    "decode_text",
    "read_bytes",
    "split_lines",
]

PathArg: TypeAlias = "str | os.PathLike[str]"

UNKNOWN_POLICIES = ("blocked", "free")

#: Class code of a character that a table does not list.
INVALID = 255


def check_unknown_policy(unknown: str) -> str:
    """Validate the ``unknown=`` option (``"blocked"`` or ``"free"``).

    Examples
    --------
    >>> check_unknown_policy("free")
    'free'

    """
    if not isinstance(unknown, str) or unknown not in UNKNOWN_POLICIES:
        raise InvalidOption(f"unknown must be 'blocked' or 'free', got {unknown!r}")
    return unknown


def read_bytes(path: PathArg) -> bytes:
    """Read a whole file; every failure is a :class:`MapFormatError` naming the file.

    Examples
    --------
    >>> read_bytes("/no/such/navlab/file.map")
    Traceback (most recent call last):
    ...
    navlab.core.errors.MapFormatError: /no/such/navlab/file.map: no such file

    """
    p = Path(path)
    try:
        return p.read_bytes()
    except FileNotFoundError:
        raise MapFormatError(path, "no such file") from None
    except IsADirectoryError:
        raise MapFormatError(path, "is a directory, not a file") from None
    except OSError as exc:
        raise MapFormatError(path, f"cannot read: {exc.strerror or exc}") from None


def decode_text(data: bytes, path: PathArg) -> str:
    """Decode UTF-8 (a leading byte-order mark is dropped); bad bytes name their line."""
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        bad = data[exc.start]
        raise MapFormatError(
            path, f"not a text file: byte 0x{bad:02x} is not valid UTF-8", line=line
        ) from None
    return text.removeprefix("\ufeff")


def split_lines(text: str) -> list[str]:
    r"""Split on ``\n`` and drop one trailing ``\r`` per line (LF and CRLF files alike).

    A final newline does not make an extra line.

    Examples
    --------
    >>> split_lines("a\r\nb\r\n")
    ['a', 'b']
    >>> split_lines("a\nb")
    ['a', 'b']

    """
    lines = text.split("\n")
    if lines and lines[-1] == "":
        lines.pop()
    return [ln[:-1] if ln.endswith("\r") else ln for ln in lines]


def char_table(classes: Mapping[str, int]) -> NDArray[np.uint8]:
    """Build a lookup table from ASCII code to class; other characters map to ``INVALID``."""
    table = np.full(129, INVALID, dtype=np.uint8)
    for ch, cls in classes.items():
        table[ord(ch)] = cls
    return table


def classify_rows(
    rows: list[str], width: int, table: NDArray[np.uint8]
) -> tuple[NDArray[np.uint8], int | None, int | None]:
    """Classify the characters of equally wide rows with a :func:`char_table`.

    Returns
    -------
    classes : ndarray of uint8, shape (len(rows), width)
        The class of each character.
    bad_row, bad_col : int or None
        0-based position of the first character the table does not know, in reading
        order; ``None`` when every character is known.

    """
    if not rows:
        return np.zeros((0, width), dtype=np.uint8), None, None
    joined = "".join(rows).encode("utf-32-le", errors="surrogatepass")
    codes = np.frombuffer(joined, dtype="<u4")
    cls = table[np.minimum(codes, len(table) - 1)].reshape(len(rows), width)
    bad = np.flatnonzero(cls == INVALID)
    if bad.size:
        r, c = divmod(int(bad[0]), width)
        return cls, r, c
    return cls, None, None


def atomic_write(files: Mapping[PathArg, bytes]) -> None:
    """Write files atomically: each goes to a temporary file beside it, then ``os.replace``.

    All temporary files are written (and synced) before any target is replaced, so a
    failure while writing leaves every target as it was and no temporary file behind.
    Failures are :class:`MapFormatError` naming the file.
    """
    temps: list[tuple[Path, Path]] = []
    current: PathArg = ""
    try:
        for target, data in files.items():
            current = target
            tp = Path(target)
            tmp = _write_temp(tp, data)
            temps.append((tmp, tp))
        for tmp, tp in temps:
            current = tp
            os.replace(tmp, tp)
    except OSError as exc:
        for tmp, _ in temps:
            with suppress(OSError):
                tmp.unlink()
        reason = exc.strerror or str(exc)
        if isinstance(exc, FileNotFoundError):
            reason = "the directory does not exist"
        raise MapFormatError(current, f"cannot write: {reason}") from None
    except BaseException:
        for tmp, _ in temps:
            with suppress(OSError):
                tmp.unlink()
        raise


def _write_temp(target: Path, data: bytes) -> Path:
    """Write ``data`` to a new hidden file beside ``target``; the umask sets its mode."""
    flags = os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_BINARY", 0)
    for _ in range(100):  # pragma: no branch - a name clash is astronomically rare
        tmp = target.with_name(f".{target.name}.{secrets.token_hex(6)}.tmp")
        try:
            fd = os.open(tmp, flags, 0o666)
        except FileExistsError:  # pragma: no cover
            continue
        break
    else:  # pragma: no cover
        raise FileExistsError(f"no free temporary name beside {target}")
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
    except BaseException:
        with suppress(OSError):
            tmp.unlink()
        raise
    return tmp
