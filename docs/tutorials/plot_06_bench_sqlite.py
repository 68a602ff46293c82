"""
A MovingAI suite into SQLite, on a Dask cluster
===============================================

MovingAI's benchmark files list queries with their published optimal lengths.
:func:`navlab.bench.runner.run_bench` (the command ``navlab bench``) runs each query
with each planner, stores one row per query and planner in an SQLite file, and checks
every planner that claims optimality against the published optimum.
:func:`navlab.bench.report.write_report` (``navlab report``) reads the file back as
tables, CSV and plots.

Here: 40 queries drawn at random (seeded) from the ``arena`` suite that ships with navlab, with A*,
Dijkstra and greedy best-first, on a Dask cluster of two workers; then the same
command again, which finds the run stored and computes nothing. On the command line::

    navlab bench arena.map.scen -a astar,dijkstra,greedy --sample 40 --seed 1 --db results.sqlite --workers 2
    navlab report results.sqlite --out report/
"""

# %%
# A run is identified by its arguments (scenario files and maps by content, planners,
# filters, time limit), not by how it is executed; each finished batch is one
# transaction, so a run killed at any moment keeps every finished row, and the same
# command resumes it. The cluster here is a ``LocalCluster`` in this process
# (threads; the kernels release the GIL); ``navlab bench --workers 2`` starts one of
# worker processes, ``--scheduler tcp://host:8786`` uses one already running.
import sqlite3
import tempfile
from pathlib import Path

from distributed import Client, LocalCluster

from navlab.bench.report import plot_against_length, write_report
from navlab.bench.runner import DaskExecutor, run_bench
from navlab.bench.store import ResultStore
from navlab.bench.suites import load_suite
from navlab.io.builtin import data_path

tmp = Path(tempfile.mkdtemp())
db = tmp / "results.sqlite"
suite = load_suite([data_path("arena.map.scen")], sample=40, seed=1)
planners = ["astar", "dijkstra", "greedy"]

with LocalCluster(n_workers=2, threads_per_worker=1, processes=False,
                  dashboard_address=None) as cluster, Client(cluster) as client:
    ex = DaskExecutor(client=client)
    with ResultStore(db) as store:
        out = run_bench(suite, planners, store, executor=ex)
    print(f"run {out.run_id} on {ex.describe()}: computed {out.computed}, "
          f"{len(out.mismatches)} missed a published optimum")

# %%
# The same arguments again (serially this time): the run is found and resumed, with
# nothing left to do.
with ResultStore(db) as store:
    again = run_bench(suite, planners, store)
print(f"run {again.run_id}: resumed {again.resumed}, computed {again.computed}")

# %%
# Reading the report: per map and planner the queries solved, times, expansions,
# suboptimality (cost / published optimum) and how many matched the optimum (only for
# planners that claim optimality: greedy claims nothing).
rep = write_report(db, tmp / "report")
print(rep.text())
print(sorted(p.name for p in rep.files))

# %%
# The rows are plain SQL (schema in :mod:`navlab.bench.store`):
with sqlite3.connect(db) as con:
    con.row_factory = sqlite3.Row
    for row in con.execute("SELECT algorithm, COUNT(*) AS n, AVG(expanded) AS expanded, "
                           "MAX(suboptimality) AS worst FROM results GROUP BY algorithm"):
        print(dict(row))
    rows = [dict(r) for r in con.execute("SELECT * FROM results")]

fig = plot_against_length(rows, "expanded")
