"""``navlab examples``: the example files that ship with navlab (:mod:`navlab.examples`)."""

from __future__ import annotations

import json
from pathlib import Path

import click

from navlab.cli._options import Command, check_output
from navlab.core.errors import EXIT_OK

__all__ = ["examples"]


@click.command(cls=Command, epilog="""\b
Examples:
  navlab examples                      # what ships, and where
  navlab examples --copy try && cd try
  navlab plan room.yaml -s 5,56 -g 55,6 --radius 0.15""")
@click.option("--copy", "folder", type=click.Path(path_type=Path), default=None,
              metavar="DIR", help="Copy every example into DIR (created if needed).")
@click.option("--force", is_flag=True, help="With --copy: overwrite files already there.")
@click.option("--path", "name", default=None, metavar="NAME",
              help="Print the installed path of one example.")
@click.option("--json", "json_out", is_flag=True, help="List the examples as JSON.")
def examples(folder: Path | None, force: bool, name: str | None, json_out: bool) -> int:
    """List the example maps and scenarios, or copy them into a folder to try and edit."""
    from navlab import examples as ex

    if name is not None:
        click.echo(str(ex.path(name)))
        return EXIT_OK
    if folder is not None:
        check_output("--copy", folder, folder=True)
        copied = ex.copy(folder, overwrite=force)
        click.echo(f"copied {len(copied)} files into {folder}: "
                   f"{' '.join(p.name for p in copied)}")
        return EXIT_OK
    rows = [{"name": e.name, "summary": e.summary, "path": str(ex.path(e.name))}
            for e in ex.EXAMPLES]
    if json_out:
        click.echo(json.dumps(rows, indent=2))
        return EXIT_OK
    width = max(len(r["name"]) for r in rows)
    for r in rows:
        click.echo(f"{r['name']:<{width}}  {r['summary']}")
    click.echo(f"\nin {Path(rows[0]['path']).parent.parent}; "
               "copy them with: navlab examples --copy DIR")
    return EXIT_OK
