"""``navlab warmup``: compile (or load) every kernel once, so that later runs start fast.

numba compiles navlab's kernels on their first use and keeps them in its disk cache
(:mod:`navlab.core.jit`). After an install or an upgrade the first command of each kind
pays those compilations; ``navlab warmup`` pays them all at once
(:func:`navlab.bench.warmup.warm_all`), one line per family with its seconds. Run again,
it only loads the kernels from the cache.
"""

from __future__ import annotations

import json

import click

from navlab.cli._options import Command, echo
from navlab.core.errors import EXIT_OK

__all__ = ["warmup"]


@click.command(cls=Command, epilog="""\b
Examples:
  navlab warmup
  navlab warmup --json""")
@click.option("--json", "json_out", is_flag=True,
              help="Print {family: seconds} as JSON on stdout (no progress lines).")
def warmup(json_out: bool) -> int:
    """Compile (or load from the cache) every kernel once, family by family.

    Later commands then find the kernels in numba's disk cache and start fast. One
    line per family with its seconds; exit 0.
    """
    import time

    from navlab.bench.warmup import warm_all
    from navlab.core import jit

    t0 = time.perf_counter()

    def line(family: str, seconds: float) -> None:
        echo(f"  {family:<14} {seconds:8.2f} s")

    if not json_out:
        where = jit.cache_dir()
        echo(f"warming up navlab's kernels (cache: {where or 'none, compiled in memory'})")
    secs = warm_all(progress=None if json_out else line)
    if json_out:
        echo(json.dumps({k: round(v, 4) for k, v in secs.items()}))
    else:
        echo(f"  {'total':<14} {time.perf_counter() - t0:8.2f} s")
    return EXIT_OK
