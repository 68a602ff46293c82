"""``navlab serve``: the playground, on loopback unless asked otherwise (:mod:`navlab.web`)."""

from __future__ import annotations

import ipaddress
import sys

import click

from navlab.cli._options import Command
from navlab.core.errors import EXIT_OK, InvalidOption

__all__ = ["serve"]


def _loopback(host: str) -> bool:
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


@click.command(cls=Command, epilog="""\b
Examples:
  navlab serve --open
  navlab serve --port 9000 --workers 2""")
@click.option("--host", default="127.0.0.1", show_default=True,
              help="Address to listen on (another than loopback only when you mean it).")
@click.option("--port", type=click.IntRange(0, 65535), default=8765, show_default=True,
              help="Port to listen on.")
@click.option("--open", "open_browser", is_flag=True, help="Open the page in a browser.")
@click.option("--workers", type=click.IntRange(min=1), default=None,
              help="Planning threads (default: the machine's cores).")
def serve(host: str, port: int, open_browser: bool, workers: int | None) -> int:
    """Serve the playground: draw a map, run and compare planners, drive the robot.

    It prints the page's address (port 8765 on 127.0.0.1 unless --host and --port say
    otherwise); the API's schema is at /docs. Stop with Ctrl-C.
    """
    try:
        import uvicorn

        from navlab.web.app import create_app
    except ImportError as e:
        raise InvalidOption(f"navlab serve needs the web extra ({e.name} is missing): "
                            "pip install 'navlab[web]'") from None
    if not _loopback(host):
        print(f"navlab serve: warning: listening on {host}, not only this machine: anyone "
              "who can reach it can use the playground", file=sys.stderr)
    app = create_app(workers=workers)
    url = f"http://{'127.0.0.1' if host in ('0.0.0.0', '::') else host}:{port}/"
    print(f"navlab playground on {url} (Ctrl-C stops it)", file=sys.stderr)
    if open_browser:
        import threading
        import webbrowser

        threading.Timer(1.0, lambda: webbrowser.open(url)).start()
    uvicorn.run(app, host=host, port=port, log_level="warning")
    return EXIT_OK
