"""``python -m navlab``: the same as the ``navlab`` command."""

from navlab.cli.app import run

if __name__ == "__main__":
    run()
