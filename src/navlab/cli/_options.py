"""Options and helpers that several commands share, in a module of their own.

The commands' modules (``app``, ``robot``, ``replan``, ``policy``, ``simulate``, ...) all
import from here and none imports another's, so there are no import cycles.
"""

from __future__ import annotations

import math
import os
import re
import tempfile
from collections.abc import Iterable, Iterator, Sequence
from contextlib import contextmanager, suppress
from pathlib import Path
from typing import TYPE_CHECKING, Any

import click

from navlab.core.errors import (
    EXIT_BUDGET,
    EXIT_NO_PATH,
    EXIT_OK,
    InvalidOption,
    MapFormatError,
)
from navlab.core.suggest import did_you_mean

if TYPE_CHECKING:
    from navlab.core.result import PlanResult

__all__ = [
    "PICTURE_SUFFIXES",
    "VIEW_NAMES",
    "Choice",
    "Command",
    "CoordinateCommand",
    "check_output",
    "check_plot_path",
    "check_split_coordinates",
    "coordinate_advice",
    "echo",
    "fmt",
    "grouped_events",
    "grouped_notes",
    "load_map_argument",
    "map_dict",
    "move_options",
    "parse_cell",
    "print_result",
    "status_code",
    "view_option",
    "with_move_options",
    "writing",
]

#: the file names a picture flag (``--plot``) takes
PICTURE_SUFFIXES = (".png", ".svg", ".pdf", ".jpg", ".jpeg")

#: the views of :data:`navlab.viz.view.VIEWS`, named here so that the command line does
#: not import matplotlib (via navlab.viz) before it draws; a test checks that they agree
VIEW_NAMES = ("known", "full", "path")


class Choice(click.Choice):
    """:class:`click.Choice` whose error suggests the closest choices.

    ``--view ful`` -> ``'ful' is not one of 'known', 'full', 'path'; did you mean
    'full'?`` (:func:`navlab.core.suggest.did_you_mean`).
    """

    def convert(self, value: Any, param: click.Parameter | None,
                ctx: click.Context | None) -> Any:
        """The matching choice; a bad value's error adds "did you mean ...?"."""
        try:
            return super().convert(value, param, ctx)
        except click.BadParameter as e:
            hint = did_you_mean(value, [str(c) for c in self.choices])
            if not hint:
                raise
            self.fail(f"{e.message.rstrip('.')}; {hint}", param, ctx)


def view_option() -> Any:
    """``--view known|full|path``: what a picture frames (every command that draws one)."""
    return click.option(
        "--view", type=Choice(list(VIEW_NAMES)), default="known", metavar="VIEW",
        help="What a picture frames: known (default), full or path.")


def move_options() -> list[Any]:
    """The move model's options, as every command that searches a grid takes them.

    ``--connectivity``, ``--diagonal-cost``, ``--corner-cutting`` (decorators, in order).
    """
    return [
        click.option("--connectivity", type=int, default=8, show_default=True,
                     help="4 or 8 neighbours."),
        click.option("--diagonal-cost", type=float, default=math.sqrt(2.0),
                     help="Cost of a diagonal step (default sqrt 2)."),
        click.option("--corner-cutting/--no-corner-cutting", default=False,
                     help="Diagonal moves past obstacle corners (default: --no-corner-cutting)."),
    ]


def with_move_options(f: Any) -> Any:
    """Decorate a command with :func:`move_options`."""
    for opt in reversed(move_options()):
        f = opt(f)
    return f


_NUMBER = r"[+-]?(?:\d+(?:\.\d*)?|\.\d+)"


def _is_int(text: str) -> bool:
    return re.fullmatch(r"[+-]?\d+", text) is not None


def coordinate_advice(text: str, flag: str, *, metres: bool = False,
                      world_flag: bool = False) -> str:
    """What to write instead of a malformed ``X,Y`` (the second half of the error).

    Examples
    --------
    >>> coordinate_advice("3;4", "--start")
    'write --start 3,4 (a comma, no space)'
    >>> coordinate_advice("3", "--start")
    'write X,Y with a comma and no space, e.g. --start 3,4'
    >>> coordinate_advice("1.5,2", "--goal", world_flag=True)
    'cells are whole numbers (column,row), e.g. --goal 1,2; for metres add --world'
    """
    nums = re.findall(_NUMBER, text)
    example = "0.5,1.25" if metres else "3,4"
    if len(nums) == 2 and (metres or all(_is_int(n) for n in nums)):
        return f"write {flag} {nums[0]},{nums[1]} (a comma, no space)"
    if len(nums) == 2:
        ints = ",".join(str(int(float(n))) for n in nums)
        more = "; for metres add --world" if world_flag else ""
        return f"cells are whole numbers (column,row), e.g. {flag} {ints}{more}"
    if len(nums) == 1:
        return f"write X,Y with a comma and no space, e.g. {flag} {example}"
    return f"e.g. {flag} {example}"


def parse_cell(text: str, flag: str, *, world_flag: bool = False) -> tuple[int, int]:
    """Parse ``"X,Y"`` into a cell; a one-line error names the flag and the value.

    ``world_flag``: the command takes ``--world`` (metres), which the error mentions
    when the value holds fractions.

    Examples
    --------
    >>> parse_cell("3, 4", "--start")
    (3, 4)
    >>> parse_cell("3", "--start")
    Traceback (most recent call last):
    ...
    navlab.core.errors.InvalidOption: --start: expected X,Y (two integers), got '3'; write X,Y ...
    """
    parts = text.replace(" ", "").split(",")
    try:
        if len(parts) != 2:
            raise ValueError
        return (int(parts[0]), int(parts[1]))
    except ValueError:
        advice = coordinate_advice(text, flag, world_flag=world_flag)
        raise InvalidOption(
            f"{flag}: expected X,Y (two integers), got {text!r}; {advice}") from None


class Command(click.Command):
    """A navlab command: its ``--help`` fits a screen.

    The help lists every option but ``-h/--help`` itself (it still works), and an
    on/off pair in one column's width: ``--corner-cutting`` when the help text names
    ``--no-corner-cutting``, else ``--[no-]progress``. The examples are the command's
    ``epilog``, so they come last.
    """

    def get_help_option(self, ctx: click.Context) -> click.Option | None:
        """``-h/--help``, left out of the option list that it prints."""
        opt = super().get_help_option(ctx)
        if opt is not None:
            opt.hidden = True
        return opt

    def format_options(self, ctx: click.Context, formatter: click.HelpFormatter) -> None:
        """The options, one a line where they fit."""
        rows = []
        for param in self.get_params(ctx):
            rv = param.get_help_record(ctx)
            if rv is None or isinstance(param, click.Argument):
                continue
            spec, text = rv
            for off in re.findall(r" / (--no-[\w-]+)", spec):
                on = off.replace("--no-", "--", 1)
                spec = spec.replace(f"{on} / {off}", on if off in text else f"--[no-]{on[2:]}")
            rows.append((spec, text))
        if rows:
            with formatter.section("Options"):
                formatter.write_dl(rows)


class CoordinateCommand(Command):
    """A command whose ``X,Y`` options catch a space written for the comma.

    The shell splits ``--start 3 4`` into ``--start 3`` and an extra argument ``4``,
    which click would report as "unexpected extra argument (4)". Before click parses,
    this finds an ``X,Y`` option (``metavar="X,Y"``) whose value and the next word are
    the two halves of a coordinate, and says ``write --start 3,4``.
    """

    def parse_args(self, ctx: click.Context, args: list[str]) -> list[str]:
        """Check for split coordinates, then parse as click does."""
        flags = {o: max(p.opts, key=len) for p in self.params
                 if isinstance(p, click.Option) and p.metavar == "X,Y" for o in p.opts}
        if not ctx.resilient_parsing:  # shell completion: no errors
            check_split_coordinates(args, flags, metres="--world" in args)
        return super().parse_args(ctx, args)


def check_split_coordinates(args: Sequence[str], flags: dict[str, str], *,
                            metres: bool = False) -> None:
    """Refuse ``--start 3 4`` (and ``--start 3, 4``): the two halves of one ``X,Y``.

    ``flags`` maps each spelling of an ``X,Y`` option to its long name.

    Examples
    --------
    >>> check_split_coordinates(["MAP", "-s", "3", "4"], {"-s": "--start"})
    Traceback (most recent call last):
    ...
    navlab.core.errors.InvalidOption: --start: ... got '3' and then '4'; write --start 3,4 (...)
    """
    half = re.compile(rf"{_NUMBER},?")
    second = re.compile(rf",?{_NUMBER}")
    for i, word in enumerate(args):
        if word == "--":
            return
        value: str | None = None
        nxt: str | None = None
        name = flags.get(word)
        if name is not None and i + 2 < len(args):
            value, nxt = args[i + 1], args[i + 2]
        elif "=" in word and word.split("=", 1)[0] in flags and i + 1 < len(args):
            name, value = flags[word.split("=", 1)[0]], word.split("=", 1)[1]
            nxt = args[i + 1]
        if name is None or value is None or nxt is None:
            continue
        if (half.fullmatch(value) and second.fullmatch(nxt)
                and (value + nxt).count(",") <= 1):
            joined = value.rstrip(",") + "," + nxt.lstrip(",")
            what = "X,Y in metres (two numbers)" if metres else "X,Y (two integers)"
            raise InvalidOption(
                f"{name}: expected {what} as one word, got {value!r} and then {nxt!r}; "
                f"write {name} {joined} (a comma, no space)")


def load_map_argument(path: Path, unknown: str) -> Any:
    """The MAP argument: a file (any format navlab reads) or ``builtin:NAME``."""
    from navlab.io import load_map

    if str(path).startswith("builtin:"):  # e.g. builtin:arena, the robot room
        from navlab.io.builtin import builtin_map

        return builtin_map(str(path)[len("builtin:"):])
    return load_map(path, unknown=unknown)


def echo(text: str = "") -> None:
    """One line on stdout."""
    click.echo(text)


def map_dict(grid: Any, path: Path) -> dict[str, Any]:
    """The ``map`` object of a command's JSON."""
    return {"file": str(path), "name": grid.name, "width": grid.width, "height": grid.height}


def check_plot_path(path: Path, flag: str = "--plot") -> None:
    """A picture file name with a suffix matplotlib writes, in a folder that can be written."""
    if path.suffix.lower() not in PICTURE_SUFFIXES:
        raise InvalidOption(f"{flag} {path}: use a .png (or .svg/.pdf/.jpg) file name")
    check_output(flag, path)


def check_output(flag: str, path: Path | None, *, folder: bool = False) -> None:
    """Check, before any work, that ``path`` (a file, or with ``folder`` a folder) can be written.

    The path must not be a folder when a file is expected (nor a file when a folder
    is), and its folder must exist and be writable, or be creatable: the missing
    folders are created to try, a temporary file written into the innermost one, and
    everything made for the try removed again, so nothing is left behind (the command
    creates the folders when it writes). A fault is one :class:`InvalidOption` line
    naming ``flag`` and ``path``.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     check_output("--plot", Path(d) / "new" / "a.png")  # new/ could be made
    ...     print(list(Path(d).iterdir()))  # and is not left behind
    []
    """
    if path is None:
        return
    p = Path(path)
    if folder:
        if p.exists() and not p.is_dir():
            raise InvalidOption(f"{flag} {p}: exists and is not a folder")
        inner = p
    else:
        if p.is_dir():
            raise InvalidOption(f"{flag} {p}: is a folder; give a file name")
        inner = p.parent
    missing: list[Path] = []
    d = inner
    while not d.exists() and not d.is_symlink() and d.parent != d:
        missing.append(d)
        d = d.parent
    if d.exists() and not d.is_dir():
        raise InvalidOption(f"{flag} {p}: cannot write there: {d} is a file, not a folder")
    made: list[Path] = []
    try:
        for m in reversed(missing):
            try:
                m.mkdir()
            except OSError as e:
                raise InvalidOption(f"{flag} {p}: cannot create the folder {m}: "
                                    f"{e.strerror or e}") from None
            made.append(m)
        try:
            fd, probe = tempfile.mkstemp(dir=inner, prefix=".navlab-", suffix=".tmp")
            os.close(fd)
            os.unlink(probe)
        except OSError as e:
            raise InvalidOption(f"{flag} {p}: cannot write into the folder {inner}: "
                                f"{e.strerror or e}") from None
    finally:
        for m in reversed(made):
            with suppress(OSError):
                m.rmdir()


@contextmanager
def writing(flag: str, path: Path | None) -> Iterator[None]:
    """Write an output: its folders are created first, a failure is one line naming the flag.

    An ``OSError`` (disk full, permission changed since :func:`check_output`) or an
    :func:`~navlab.io._common.atomic_write` failure becomes an :class:`InvalidOption`
    (exit 2) that names ``flag`` and the file, not a traceback.
    """
    try:
        if path is not None:
            target = Path(path)
            target.parent.mkdir(parents=True, exist_ok=True)
        yield
    except MapFormatError as e:
        if not e.reason.startswith("cannot write"):  # a bad input file read meanwhile
            raise
        raise InvalidOption(f"{flag} {e.path}: {e.reason}") from None
    except OSError as e:
        where = path if path is not None else e.filename
        raise InvalidOption(f"{flag} {where}: cannot write: {e.strerror or e}") from None


def grouped_notes(items: Iterable[tuple[str, str]]) -> list[tuple[list[str], str]]:
    """Notes once each, in order: ``(who, note)`` pairs grouped by the note's text.

    A note that starts with its owner's name (``"rrt plans straight segments ..."``)
    is grouped without it, so the same remark about several planners is one line.

    Examples
    --------
    >>> grouped_notes([("prm", "prm takes no k (ignored)"), ("rrt", "rrt takes no k (ignored)"),
    ...                ("bfs", "BFS minimises moves"), ("prm", "prm takes no k (ignored)")])
    [(['prm', 'rrt'], 'takes no k (ignored)'), (['bfs'], 'BFS minimises moves')]
    """
    groups: dict[str, list[str]] = {}
    for who, note in items:
        text = note[len(who) + 1:] if who and note.startswith(who + " ") else note
        owners = groups.setdefault(text, [])
        if who not in owners:
            owners.append(who)
    return [(owners, text) for text, owners in groups.items()]


def grouped_events(events: Iterable[dict[str, Any]], kinds: Iterable[str]) -> list[str]:
    """A run's events of ``kinds`` as text lines, each kind and note once, in order.

    An event that recurs (the same "no path" at every re-plan) is one line with its
    count and the time of the last one.

    Examples
    --------
    >>> evs = [{"t": 1.0, "kind": "no path", "note": "boxed in"}, {"t": 1.5, "kind": "hit",
    ...        "note": "wall"}, {"t": 2.5, "kind": "no path", "note": "boxed in"}]
    >>> for line in grouped_events(evs, ["no path"]):
    ...     print(line)
    t=1.0 s no path: boxed in (2 times, the last at t=2.5 s)
    """
    wanted = set(kinds)
    groups: dict[tuple[str, str], list[float]] = {}
    for ev in events:
        if ev["kind"] in wanted:
            groups.setdefault((ev["kind"], str(ev["note"])), []).append(float(ev["t"]))
    lines = []
    for (kind, note), times in groups.items():
        line = f"t={times[0]:.1f} s {kind}: {note}"
        if len(times) > 1:
            line += f" ({len(times)} times, the last at t={times[-1]:.1f} s)"
        lines.append(line)
    return lines


def status_code(results: list[PlanResult]) -> int:
    """The exit code of a command that planned: 0 found, 3 budget, 1 no path."""
    if any(r.found for r in results):
        return EXIT_OK
    if any(r.status.budget_reached for r in results):
        return EXIT_BUDGET
    return EXIT_NO_PATH


def fmt(v: float, digits: int = 4) -> str:
    """A number for a table: ``-`` for infinity, no trailing zeros."""
    return "-" if not math.isfinite(v) else f"{v:.{digits}f}".rstrip("0").rstrip(".")


def print_result(r: PlanResult, grid: Any, *, skip_notes: Iterable[str] = ()) -> None:
    """``navlab plan``'s text report of one result.

    Each note once; ``skip_notes`` are printed elsewhere (the reason of no path, on
    stderr) and not again here.
    """
    head = f"{r.algorithm}: {r.status.value}"
    echo(head)
    if r.found:
        echo(f"  cost      {fmt(r.cost, 6)}")
        length = fmt(r.length, 6)
        if grid.resolution is not None:
            length += f" cells = {fmt(r.length * grid.resolution, 4)} m"
        echo(f"  length    {length}")
        echo(f"  steps     {r.steps}")
    echo(f"  expanded  {r.expanded}")
    echo(f"  generated {r.generated}")
    echo(f"  frontier  {r.max_frontier} (peak)")
    st = r.stats or {}
    if "samples" in st:
        echo(f"  samples   {st['samples']}")
    if "collision_checks" in st:
        echo(f"  checks    {st['collision_checks']} (collision)")
    if st.get("time_to_first_ms") is not None:
        echo(f"  first     {fmt(st['time_to_first_ms'], 3)} ms (time to the first path)")
    echo(f"  time      {fmt(r.time_ms, 3)} ms")
    if r.setup_ms > 0:
        what = ("numba's kernels compiled or loaded from its disk cache" if r.compiled
                else "tables built for this map")
        echo(f"  setup     {fmt(r.setup_ms, 1)} ms (once per process, not in time: {what})")
    from navlab.bench.tables import guarantee_text, outcome_text

    echo(f"  guarantee {guarantee_text(r)}")
    echo(f"  result    {outcome_text(r)}")
    skip = set(skip_notes)
    for note in dict.fromkeys(r.notes):  # each note once, in order
        if note not in skip:
            echo(f"  note: {note}")
    if r.found:
        if r.path_is_cells:
            cells = " ".join(f"{x},{y}" for x, y in r.path.tolist())
        else:
            cells = " ".join(f"{fmt(x)},{fmt(y)}" for x, y in r.path.tolist())
        echo(f"  path      {cells}")
