"""Benchmark suites: MovingAI scenario sets, a results database, reports, scale-out.

The pieces, each usable on its own (``navlab bench`` and ``navlab report`` are thin
layers over them)::

    from navlab.bench import load_suite, run_bench, ResultStore, write_report

    suite = load_suite(["arena.map.scen"], limit=50)            # lines + maps, checked
    with ResultStore("results.sqlite") as store:                # one SQLite file
        outcome = run_bench(suite, ["astar", "dijkstra"], store)  # resumes if interrupted
    write_report("results.sqlite", "report/")                   # tables, CSV, plots

* :mod:`navlab.bench.suites`: scenario files to queries, filters, run identity, batches.
* :mod:`navlab.bench.runner`: one query, one batch; serial, process-pool and Dask
  executors; the client loop that writes the store.
* :mod:`navlab.bench.store`: the SQLite schema and transactional writes.
* :mod:`navlab.bench.report`: summary tables, Markdown/CSV and plots.
"""

from navlab.bench.report import Report, bucket_table, load_rows, summary_table, write_report
from navlab.bench.runner import (
    BenchOutcome,
    DaskExecutor,
    DaskUnavailable,
    ProcessExecutor,
    RunFailed,
    SerialExecutor,
    cost_matches,
    make_executor,
    row_to_json,
    run_batch,
    run_bench,
    run_query,
)
from navlab.bench.store import ResultStore
from navlab.bench.suites import (
    Batch,
    Suite,
    load_suite,
    make_batches,
    parse_algorithms,
    parse_buckets,
    run_identity,
)

__all__ = [
    "Batch",
    "BenchOutcome",
    "DaskExecutor",
    "DaskUnavailable",
    "ProcessExecutor",
    "Report",
    "ResultStore",
    "RunFailed",
    "SerialExecutor",
    "Suite",
    "bucket_table",
    "cost_matches",
    "load_rows",
    "load_suite",
    "make_batches",
    "make_executor",
    "parse_algorithms",
    "parse_buckets",
    "row_to_json",
    "run_batch",
    "run_bench",
    "run_identity",
    "run_query",
    "summary_table",
    "write_report",
]
