"""``navlab bench`` and ``navlab report``: thin click layers over :mod:`navlab.bench`.

Registered on the main group in :mod:`navlab.cli.app`; errors go through its
``main()`` (a :class:`~navlab.core.errors.NavlabError` is one line on stderr and its
exit code).
"""

from __future__ import annotations

import json
import sqlite3
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import click

from navlab.cli._options import Command, check_output, writing
from navlab.core.errors import EXIT_OK, EXIT_VERIFY_FAILED, InvalidOption

__all__ = ["bench", "report"]


def _echo(text: str = "") -> None:
    click.echo(text)


class _RichProgress:
    """``progress(done, total)`` drawn with rich on stderr: bar, queries/s, ETA."""

    def __init__(self) -> None:
        from rich.console import Console
        from rich.progress import (
            BarColumn,
            MofNCompleteColumn,
            Progress,
            ProgressColumn,
            Task,
            TextColumn,
            TimeElapsedColumn,
            TimeRemainingColumn,
        )
        from rich.text import Text

        class RateColumn(ProgressColumn):
            def render(self, task: Task) -> Text:
                speed = task.finished_speed or task.speed
                return Text("- q/s" if speed is None else f"{speed:,.0f} q/s")

        self._progress = Progress(
            TextColumn("[bold]bench"), BarColumn(), MofNCompleteColumn(), RateColumn(),
            TextColumn("eta"), TimeRemainingColumn(), TimeElapsedColumn(),
            console=Console(stderr=True), transient=False,
        )
        self._task: Any = None

    def __call__(self, done: int, total: int) -> None:
        if self._task is None:
            self._task = self._progress.add_task("bench", total=total, completed=done)
            self._progress.start()
        else:
            self._progress.update(self._task, completed=done)

    def close(self) -> None:
        if self._task is not None:
            self._progress.stop()


def _queries(n: int) -> str:
    return f"{n} query" if n == 1 else f"{n} queries"


def _json_line(row: dict[str, Any]) -> None:
    from navlab.bench.runner import row_to_json

    sys.stdout.write(json.dumps(row_to_json(row)) + "\n")
    sys.stdout.flush()


@click.command(cls=Command, epilog="""\b
Examples:
  navlab bench "$(navlab examples --path arena.map.scen)" -a astar,jps --limit 20
  navlab bench "$(navlab examples --path arena.map.scen)" -a astar,dijkstra --db results.sqlite
  navlab report results.sqlite --out report""")
@click.argument("scen_files", nargs=-1, required=True, metavar="SCEN...",
                type=click.Path(path_type=Path))
@click.option("--map-dir", type=click.Path(path_type=Path), default=None, metavar="DIR",
              help="Folder of the maps (default: beside each scenario file).")
@click.option("--algorithms", "-a", default=None, metavar="A,B,...",
              help="Comma-separated planner names (default: every registered planner).")
@click.option("--db", type=click.Path(path_type=Path), default=None, metavar="FILE.sqlite",
              help="Store results here; rerunning with the same arguments resumes.")
@click.option("--json", "json_out", is_flag=True,
              help="Print one JSON object per query (JSON lines) on stdout.")
@click.option("--workers", type=int, default=None, metavar="N",
              help="Run on a local Dask cluster of N worker processes (navlab[dask]).")
@click.option("--scheduler", default=None, metavar="ADDRESS",
              help="Run on an existing Dask cluster, e.g. tcp://host:8786 (navlab[dask]).")
@click.option("--processes", type=int, default=None, metavar="N",
              help="Run on a local pool of N processes (no Dask needed).")
@click.option("--limit", type=int, default=None, metavar="K",
              help="At most the first K lines of each scenario file.")
@click.option("--sample", type=int, default=None, metavar="K",
              help="A seeded random sample of K lines of each file (see --seed).")
@click.option("--seed", type=int, default=0, show_default=True, help="Seed of --sample.")
@click.option("--buckets", default=None, metavar="LIST",
              help="Only these buckets, e.g. 0,3,10-19.")
@click.option("--time-limit", type=float, default=None, metavar="SECONDS",
              help="Per-query time budget (a query stopped by it is not a mismatch).")
@click.option("--chunk", type=int, default=64, show_default=True, metavar="LINES",
              help="Scenario lines per batch sent to a worker.")
@click.option("--progress/--no-progress", default=None,
              help="Progress bar on stderr (default: on a terminal, without --json).")
def bench(scen_files: tuple[Path, ...], map_dir: Path | None, algorithms: str | None,
          db: Path | None, json_out: bool, workers: int | None, scheduler: str | None,
          processes: int | None, limit: int | None, sample: int | None, seed: int,
          buckets: str | None, time_limit: float | None, chunk: int,
          progress: bool | None) -> int:
    """Run every line of MovingAI scenario files (SCEN...) with each planner.

    A planner that claims optimality must match each published optimum to 1e-4
    relative. Exit 0 when every claimed optimum matched, 4 when some did not, 2 on
    bad input, 5 when a worker pool or cluster failed, 130 interrupted (rerun to resume).
    """
    from navlab.bench.runner import make_executor, require_dask, run_bench
    from navlab.bench.store import ResultStore
    from navlab.bench.suites import load_suite, parse_algorithms, parse_buckets

    names = parse_algorithms(algorithms)
    bucket_set = parse_buckets(buckets)
    check_output("--db", db)
    if sum(x is not None for x in (workers, scheduler, processes)) > 1:
        raise InvalidOption("give at most one of --workers, --scheduler and --processes")
    if workers is not None or scheduler is not None:
        require_dask()  # a missing extra is an error before any work
    # Every file, line and map is checked before a cluster starts.
    suite = load_suite(scen_files, map_dir=map_dir, buckets=bucket_set, limit=limit,
                       sample=sample, seed=seed)
    show = progress if progress is not None else (sys.stderr.isatty() and not json_out)
    with _db_errors(db), ResultStore(db if db is not None else ":memory:") as store, \
            make_executor(workers=workers, scheduler=scheduler, processes=processes) as executor:
        bar = _RichProgress() if show else None
        try:
            outcome = run_bench(suite, names, store, executor=executor,
                                time_limit=time_limit, chunk=chunk, progress=bar,
                                on_row=_json_line if json_out else None)
        finally:
            if bar is not None:
                bar.close()
        rows = [] if json_out else list(store.iter_rows([outcome.run_id]))
    if not json_out:
        from navlab.bench.report import summary_table
        from navlab.bench.tables import format_table

        _echo(f"run {outcome.run_id}: {_queries(outcome.total)} ({outcome.resumed} already "
              f"stored, {outcome.computed} computed in {outcome.elapsed_s:.2f} s, "
              f"{outcome.queries_per_second:.1f} queries/s) on {outcome.executor}")
        _echo(f"results: {db}" if db is not None
              else "results not stored (give --db FILE.sqlite to keep and resume them)")
        _echo()
        _echo(format_table(*summary_table(rows)))
    if outcome.mismatches:
        from navlab.bench.report import _mismatch_lines

        lines = _mismatch_lines(outcome.mismatches)
        if json_out:
            click.echo(f"navlab bench: {lines[1].strip()} (first: {lines[2].strip()})",
                       err=True)
        else:
            for ln in lines:
                _echo(ln)
        return EXIT_VERIFY_FAILED
    if not json_out:
        claimed = sum(1 for r in rows if r["matches_optimal"] is not None)
        if claimed:
            _echo(f"\nevery optimal planner matched the published optimum ({_queries(claimed)})")
    return EXIT_OK


@contextmanager
def _db_errors(db: Path | None) -> Iterator[None]:
    """A database that cannot be written any more (disk full, ...): one line, exit 2."""
    try:
        yield
    except sqlite3.OperationalError as e:
        raise InvalidOption(f"--db {db if db is not None else ':memory:'}: cannot write: "
                            f"{e}") from None


@click.command(cls=Command, epilog="""\b
Examples:
  navlab bench "$(navlab examples --path arena.map.scen)" -a astar,dijkstra --db results.sqlite
  navlab report results.sqlite
  navlab report results.sqlite --out report""")
@click.argument("db", metavar="FILE.sqlite", type=click.Path(path_type=Path))
@click.option("--out", "-o", type=click.Path(path_type=Path), default=None, metavar="DIR",
              help="Folder for report.md, summary.csv, buckets.csv and the plots "
              "(default: FILE-report beside the database).")
@click.option("--run", "run_id", default=None, metavar="ID",
              help="Only the run whose id starts with ID (default: every run).")
def report(db: Path, out: Path | None, run_id: str | None) -> int:
    """Summarize a benchmark database: per map and planner, by bucket, with plots.

    Prints the summary table and writes Markdown, CSV and PNG files to --out.
    """
    from navlab.bench.report import write_report

    target = out if out is not None else db.with_name(db.stem + "-report")
    check_output("--out", target, folder=True)
    with writing("--out", None):
        rep = write_report(db, target, run=run_id)
    _echo(rep.text())
    _echo()
    _echo(f"{rep.rows} results; wrote " + ", ".join(str(p) for p in rep.files))
    return EXIT_OK
