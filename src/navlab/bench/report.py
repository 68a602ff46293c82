"""Reports of a benchmark database: tables (terminal, Markdown, CSV) and plots.

Everything is computed from the rows of a :class:`~navlab.bench.store.ResultStore`:

* the **summary**, one row per map and planner: queries, how many were solved,
  mean and median search time, mean and median expansions, mean and worst
  suboptimality (cost / published optimum, over solved queries), and, for planners
  that claim optimality, how many costs matched the published optimum;
* **suboptimality by bucket**, one row per map, planner and bucket (bucket =
  ``floor(optimal / 4)`` in the MovingAI sets): queries, mean and worst
  suboptimality, median time;
* **plots**: search time and expansions against path length (the published optimal
  length), one panel per map, at most eight planners a panel (more planners: a row of
  panels per group, each with its own legend), each planner of a panel in its own
  colour: every query as a faint dot, and the medians per bucket (per length quantile
  bin when there are more than 30 buckets) as a line.

A database that holds several runs is reported run by run, never summed: the tables
then start with a ``run`` column (the first characters of the run id, which
``navlab report --run`` takes), so each row's counts are those of one run of one
scenario file.

:func:`write_report` writes ``report.md``, ``summary.csv``, ``buckets.csv``,
``time_vs_length.png`` and ``expanded_vs_length.png`` (each atomically).
"""

from __future__ import annotations

import csv
import io
import math
import statistics
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, cast

import numpy as np

from navlab.bench.store import ResultStore
from navlab.bench.tables import format_table
from navlab.core.errors import InvalidOption, MapFormatError
from navlab.io._common import PathArg, atomic_write
from navlab.planners import registry

if TYPE_CHECKING:  # matplotlib is imported when a plot is drawn, not for the tables
    from matplotlib.figure import Figure

__all__ = [
    "BUCKET_COLUMNS",
    "SUMMARY_COLUMNS",
    "Report",
    "bucket_table",
    "load_rows",
    "plot_against_length",
    "summary_table",
    "write_report",
]

SUMMARY_COLUMNS = ("map", "algorithm", "queries", "solved", "mean ms", "median ms",
                   "mean expanded", "median expanded", "mean subopt", "max subopt",
                   "optimum matched")
BUCKET_COLUMNS = ("map", "algorithm", "bucket", "queries", "solved", "mean subopt",
                  "max subopt", "median ms")

Table = tuple[list[str], list[list[str]]]


def load_rows(db: PathArg, *, run: str | None = None) -> tuple[list[dict[str, Any]],
                                                             list[dict[str, Any]]]:
    """The runs and result rows of a database (of one run, given a run-id prefix).

    Raises
    ------
    MapFormatError
        The file is missing or not a navlab results database.
    InvalidOption
        No run matches ``run``, or the database has no results.
    """
    if not Path(db).is_file():
        raise MapFormatError(db, "no such file")
    with ResultStore(db, create=False) as store:
        runs = store.runs()
        if run is not None:
            runs = [r for r in runs if r["run_id"].startswith(run)]
            if not runs:
                raise InvalidOption(f"--run {run}: no run with that id in {db}")
        rows = list(store.iter_rows([r["run_id"] for r in runs]))
    if not rows:
        raise InvalidOption(f"{db}: no benchmark results in it yet")
    return runs, rows


def _order(rows: Iterable[dict[str, Any]]) -> list[tuple[str, str, str]]:
    """The (run, map, planner) keys of ``rows`` in report order."""
    rank = {n: i for i, n in enumerate(registry.names())}
    keys = {(_run(r), r["map"], r["algorithm"]) for r in rows}
    return sorted(keys, key=lambda k: (k[0], k[1], rank.get(k[2], len(rank)), k[2]))


def _run(r: dict[str, Any]) -> str:
    return str(r.get("run_id", ""))


def _many_runs(rows: Sequence[dict[str, Any]]) -> bool:
    return len({_run(r) for r in rows}) > 1


#: Run ids are shown by their first characters, as ``navlab report --run`` takes them.
RUN_ID_CHARS = 8


def _f(v: float | None, digits: int) -> str:
    if v is None or not math.isfinite(v):
        return "-"
    return f"{v:.{digits}f}"


def _mean(xs: Sequence[float]) -> float | None:
    return statistics.fmean(xs) if xs else None


def _median(xs: Sequence[float]) -> float | None:
    return statistics.median(xs) if xs else None


def summary_table(rows: Sequence[dict[str, Any]]) -> Table:
    """One row per map and planner (see the module docstring); strings, ready to print.

    Examples
    --------
    >>> row = dict(map="a.map", algorithm="astar", status="found", time_ms=2.0,
    ...            expanded=10, suboptimality=1.0, claims_optimal=1, matches_optimal=1,
    ...            bucket=0)
    >>> head, body = summary_table([row, {**row, "time_ms": 4.0, "expanded": 30}])
    >>> dict(zip(head, body[0]))["median ms"], body[0][-1]
    ('3.000', '2/2')
    """
    groups: dict[tuple[str, str, str], list[dict[str, Any]]] = {}
    for r in rows:
        groups.setdefault((_run(r), r["map"], r["algorithm"]), []).append(r)
    many = _many_runs(rows)
    out = []
    for key in _order(rows):
        g = groups[key]
        times = [r["time_ms"] for r in g]
        exp = [float(r["expanded"]) for r in g]
        subs = [r["suboptimality"] for r in g if r["suboptimality"] is not None]
        solved = sum(r["status"] == "found" for r in g)
        claimed = [r for r in g if r["claims_optimal"] and r["matches_optimal"] is not None]
        matched = sum(int(r["matches_optimal"]) for r in claimed)
        out.append([*([key[0][:RUN_ID_CHARS]] if many else []),
            key[1], key[2], str(len(g)), f"{solved}/{len(g)}",
            _f(_mean(times), 3), _f(_median(times), 3),
            _f(_mean(exp), 1), _f(_median(exp), 1),
            _f(_mean(subs), 4), _f(max(subs) if subs else None, 4),
            f"{matched}/{len(claimed)}" if claimed else "-",
        ])
    return (["run"] if many else []) + list(SUMMARY_COLUMNS), out


def bucket_table(rows: Sequence[dict[str, Any]]) -> Table:
    """Suboptimality (and median time) by map, planner and bucket.

    Examples
    --------
    >>> row = dict(map="a.map", algorithm="greedy", status="found", time_ms=1.0,
    ...            suboptimality=1.5, bucket=3)
    >>> bucket_table([row])[1]
    [['a.map', 'greedy', '3', '1', '1/1', '1.5000', '1.5000', '1.000']]
    """
    groups: dict[tuple[str, str, str, int], list[dict[str, Any]]] = {}
    for r in rows:
        groups.setdefault((_run(r), r["map"], r["algorithm"], int(r["bucket"])),
                          []).append(r)
    many = _many_runs(rows)
    out = []
    for run, m, a in _order(rows):
        for b in sorted(k[3] for k in groups if k[:3] == (run, m, a)):
            g = groups[(run, m, a, b)]
            subs = [r["suboptimality"] for r in g if r["suboptimality"] is not None]
            solved = sum(r["status"] == "found" for r in g)
            out.append([*([run[:RUN_ID_CHARS]] if many else []),
                        m, a, str(b), str(len(g)), f"{solved}/{len(g)}",
                        _f(_mean(subs), 4), _f(max(subs) if subs else None, 4),
                        _f(_median([r["time_ms"] for r in g]), 3)])
    return (["run"] if many else []) + list(BUCKET_COLUMNS), out


def _csv(table: Table) -> bytes:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(table[0])
    w.writerows(table[1])
    return buf.getvalue().encode("utf-8")


_METRICS = {
    "time_ms": ("search time (ms)", "Search time against path length"),
    "expanded": ("nodes expanded", "Expansions against path length"),
}


_MAX_BINS = 30


def _binned_medians(x: np.ndarray, y: np.ndarray,
                    bucket: np.ndarray) -> tuple[list[float], list[float]]:
    """Medians of ``x`` and ``y`` per bucket, or per length bin when buckets are many.

    With more than ``_MAX_BINS`` buckets (a long file: maze512 has about 1800) the
    lengths are cut at quantiles into at most ``_MAX_BINS`` bins instead, so the
    line stays readable.
    """
    keys = np.unique(bucket)
    if len(keys) > _MAX_BINS:
        edges = np.unique(np.quantile(x, np.linspace(0.0, 1.0, _MAX_BINS + 1)))
        bucket = np.clip(np.searchsorted(edges, x, side="right") - 1, 0, len(edges) - 2)
        keys = np.unique(bucket)
    bx = [float(np.median(x[bucket == k])) for k in keys]
    by = [float(np.median(y[bucket == k])) for k in keys]
    return bx, by


#: At most this many planners share a panel (more get further rows of panels).
MAX_SERIES = 8
#: Distinct colours of a panel's series: tab10 without its grey and olive.
SERIES_COLORS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b",
                 "#e377c2", "#17becf")
_MAX_COLS = 3


def _groups(algos: Sequence[str], size: int = MAX_SERIES) -> list[list[str]]:
    """``algos`` cut into the fewest groups of at most ``size``, as even as can be.

    >>> [len(g) for g in _groups([str(i) for i in range(10)])]
    [5, 5]
    """
    k = max(1, -(-len(algos) // size))
    base, extra = divmod(len(algos), k)
    out, i = [], 0
    for j in range(k):
        n = base + (j < extra)
        out.append(list(algos[i:i + n]))
        i += n
    return out


def _spread_is_large(values: Iterable[float]) -> bool:
    v = [x for x in values if x > 0]
    return bool(v) and max(v) / min(v) >= 20.0


def plot_against_length(rows: Sequence[dict[str, Any]], metric: str = "time_ms") -> Figure:
    """A figure of ``metric`` (``time_ms`` or ``expanded``) against path length.

    Small multiples: one panel per map, each with at most :data:`MAX_SERIES` planners
    (with more planners, one row of panels per group of them, each row with its own
    legend, below it), every planner of a panel in its own colour. The x axis is the
    published optimal length of each query (cells); faint dots are single queries,
    lines the median per bucket. An axis whose values spread over more than a factor
    of 20 is logarithmic (non-positive values are left out).

    Examples
    --------
    >>> rows = [dict(algorithm="astar", optimal=float(i), bucket=i // 4, time_ms=0.1 * i,
    ...              expanded=i) for i in range(1, 20)]
    >>> fig = plot_against_length(rows, "expanded")
    >>> fig.axes[0].get_ylabel()
    'nodes expanded'
    """
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D
    from matplotlib.ticker import FuncFormatter

    from navlab.viz._layout import DOCS_WIDTH_PX, MIN_TEXT_PT

    if metric not in _METRICS:
        raise InvalidOption(f"metric must be one of {', '.join(_METRICS)}, got {metric!r}")
    ylabel, title = _METRICS[metric]
    rank = {n: i for i, n in enumerate(registry.names())}
    algos = sorted({r["algorithm"] for r in rows}, key=lambda a: (rank.get(a, len(rank)), a))
    maps = sorted({str(r.get("map") or "") for r in rows}) or [""]
    kept = [r for r in rows if r[metric] is not None and r[metric] > 0]
    groups = _groups(algos) if algos else [[]]
    ncols = min(len(maps), _MAX_COLS)
    map_rows = -(-len(maps) // ncols)
    width = 8.0 if ncols > 1 else 7.0
    dpi = 100.0
    fs = MIN_TEXT_PT * max(1.0, width * dpi / DOCS_WIDTH_PX)  # (navlab.viz._layout.font_pt)
    line = 1.3 * fs / 72.0
    panel_h = 2.6 if ncols > 1 else 3.6
    # a block (a group of planners): its rows of panels (title, map, ticks, x label)
    # and its legend below them
    legend_rows = [-(-len(g) // 4) for g in groups]
    block_h = [map_rows * (panel_h + 4.0 * line) + (n + 0.8) * line for n in legend_rows]
    fig = Figure(figsize=(width, sum(block_h) + 2.0 * line), dpi=dpi, layout="constrained")
    fig.suptitle(title + " (dots: queries, lines: medians by length)", fontsize=fs * 1.1)
    subs: list[Any] = [fig] if len(groups) == 1 else list(
        np.atleast_1d(cast(Any, fig.subfigures(len(groups), 1, height_ratios=block_h))))
    xlog = _spread_is_large(float(r["optimal"]) for r in kept)
    ylog = _spread_is_large(float(r[metric]) for r in kept)
    first: Any = None
    for gi, (sub, group) in enumerate(zip(subs, groups, strict=True)):
        axes = sub.subplots(map_rows, ncols, squeeze=False)
        color = {a: SERIES_COLORS[i] for i, a in enumerate(group)}
        for mi, ax in enumerate(axes.ravel()):
            if mi >= len(maps):
                ax.set_visible(False)
                continue
            m = maps[mi]
            if first is None:
                first = ax
            else:  # the same scales in every panel, so panels compare at a glance
                ax.sharex(first)
                ax.sharey(first)
            for algo in group:
                sel = [r for r in kept if r["algorithm"] == algo and str(r.get("map") or "") == m]
                if not sel:
                    continue
                x = np.array([r["optimal"] for r in sel], dtype=float)
                y = np.array([r[metric] for r in sel], dtype=float)
                alpha = min(0.5, max(0.04, 8.0 / math.sqrt(len(x))))  # fainter as dots pile up
                ax.scatter(x, y, s=5, alpha=alpha, color=color[algo], linewidths=0,
                           rasterized=True)
                bx, by = _binned_medians(x, y, np.array([r["bucket"] for r in sel]))
                ax.plot(bx, by, color=color[algo], linewidth=1.6, marker="o", markersize=2.5,
                        label=algo)
            if ax is first:
                if ylog:
                    ax.set_yscale("log")
                if xlog:
                    ax.set_xscale("log")
                    # lengths as plain numbers, at 1, 2, 5, 10, 20, 50, ... (matplotlib
                    # labels every minor tick of a short log axis, 2x10^0, 3x10^0, ...,
                    # and they run into each other)
                    ax.xaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
                    ax.xaxis.set_minor_formatter(FuncFormatter(
                        lambda v, _: f"{v:g}" if f"{v:.0e}"[0] in "25" else ""))
            head = Path(m).name if m else ""
            if len(groups) > 1:
                head = (head + ": " if head else "") + f"planners {gi + 1} of {len(groups)}"
            if head:
                ax.set_title(head, fontsize=fs)
            ax.set_xlabel("path length (cells)", fontsize=fs)
            if mi % ncols == 0:
                ax.set_ylabel(ylabel, fontsize=fs)
            ax.tick_params(labelsize=fs)
            ax.grid(True, which="major", alpha=0.3)
        if group:
            handles = [Line2D([], [], color=color[a], linewidth=1.6, marker="o",
                              markersize=4, label=a) for a in group]
            sub.legend(handles=handles, loc="outside lower center", ncols=min(4, len(group)),
                       fontsize=fs, frameon=False)
    return fig


@dataclass
class Report:
    """What :func:`write_report` produced."""

    summary: Table
    buckets: Table
    runs: list[dict[str, Any]]
    mismatches: list[dict[str, Any]]
    files: list[Path] = field(default_factory=list)
    rows: int = 0

    def text(self) -> str:
        """The terminal version: runs, the summary table and the mismatches."""
        lines = [_runs_line(r) for r in self.runs]
        lines += ["", format_table(*self.summary)]
        lines += _mismatch_lines(self.mismatches)
        return "\n".join(lines)


def _runs_line(r: dict[str, Any]) -> str:
    state = "finished " + r["finished_at"] if r["finished_at"] else "unfinished"
    return (f"run {r['run_id']}: {r['done']}/{r['total']} queries, "
            f"started {r['started_at']}, {state}, navlab {r['navlab_version']}")


def _mismatch_lines(rows: Sequence[dict[str, Any]], limit: int = 20) -> list[str]:
    if not rows:
        return []
    n = len(rows)
    out = ["", f"{n} {'query' if n == 1 else 'queries'} missed the published optimum:"]
    for r in rows[:limit]:
        got = "no path" if r["cost"] is None else f"cost {r['cost']:.8f}"
        out.append(f"  {Path(r['scen']).name}:{r['line']} {r['algorithm']}: {got}, "
                   f"published {r['optimal']:.8f} ({r['status']})")
    if len(rows) > limit:
        out.append(f"  ... and {len(rows) - limit} more")
    return out


def _markdown(rep: Report, db: str) -> str:
    parts = [f"# Benchmark report: {Path(db).name}", ""]
    parts += [f"- {_runs_line(r)}" for r in rep.runs]
    parts += ["", "## Summary per map and planner", "",
              format_table(*rep.summary, markdown=True), ""]
    if rep.mismatches:
        parts += ["## Published optima missed", "", *(
            ln.strip() for ln in _mismatch_lines(rep.mismatches, limit=200)[2:]), ""]
    parts += ["## Suboptimality by bucket", "",
              format_table(*rep.buckets, markdown=True), "",
              "## Plots", "", "![time](time_vs_length.png)", "",
              "![expanded](expanded_vs_length.png)", ""]
    return "\n".join(parts)


def write_report(db: PathArg, out: PathArg, *, run: str | None = None) -> Report:
    """Summarize a benchmark database into ``out``: Markdown, CSV and plots.

    Parameters
    ----------
    db : path
        The SQLite file ``navlab bench --db`` wrote.
    out : path
        Folder for the files (created).
    run : str, optional
        Only the run whose id starts with this; default every run in the file.

    Returns
    -------
    Report
        The tables, the runs covered, the missed optima and the files written.
    """
    from navlab.viz import save_figure

    runs, rows = load_rows(db, run=run)
    mism = [r for r in rows if r["matches_optimal"] == 0]
    rep = Report(summary_table(rows), bucket_table(rows), runs, mism, rows=len(rows))
    target = Path(out)
    if target.exists() and not target.is_dir():
        raise InvalidOption(f"--out {target}: exists and is not a folder")
    target.mkdir(parents=True, exist_ok=True)
    files: dict[PathArg, bytes] = {
        target / "report.md": _markdown(rep, str(db)).encode("utf-8"),
        target / "summary.csv": _csv(rep.summary),
        target / "buckets.csv": _csv(rep.buckets),
    }
    atomic_write(files)
    rep.files.extend(Path(p) for p in files)
    for metric, name in (("time_ms", "time_vs_length.png"), ("expanded", "expanded_vs_length.png")):
        rep.files.append(save_figure(plot_against_length(rows, metric), target / name))
    return rep
