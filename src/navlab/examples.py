"""The example files that ship with navlab: maps, a scenario, a change file.

The README and the docs use these files, so every command there runs from any
directory on an installed package. Get a file's path, or copy them all into a folder
of your own to edit (``navlab examples --copy DIR`` does the same)::

    >>> from navlab import examples
    >>> examples.path("room.yaml").name
    'room.yaml'
    >>> [e.name for e in examples.EXAMPLES][:2]
    ['room.yaml', 'room-changes.json']

=====================  ==============================================================
name                   what it is
=====================  ==============================================================
``room.yaml``          a ROS ``map_server`` map (YAML + ``room.pgm``): a 3.2 m room at
                       0.05 m per cell, two inner walls with doorways, furniture and a
                       corner never scanned (unknown)
``room-changes.json``  a change file for ``navlab replan`` on ``room.yaml``: the robot
                       moves, a box appears in its way, part of it goes
``my-world.yaml``      a simulator scenario (``navlab simulate``): an 8 x 4 m room with a
                       box the map does not show and a person walking across
``arena.map``          MovingAI's ``arena`` map (49 x 49) from the Dragon Age benchmark
``arena.map.scen``     its 130 scenario lines with the published optimal lengths
                       (``navlab bench arena.map.scen``)
=====================  ==============================================================
"""

from __future__ import annotations

import shutil
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

from navlab.core.errors import InvalidOption

__all__ = ["EXAMPLES", "Example", "copy", "names", "path"]


@dataclass(frozen=True)
class Example:
    """One example file.

    Attributes
    ----------
    name : str
        The file name (what :func:`path` takes).
    where : str
        Its place in the package's ``data`` folder.
    summary : str
        One line for listings.
    companions : tuple of str
        Files it needs beside it (a ROS map's image), copied with it.
    """

    name: str
    where: str
    summary: str
    companions: tuple[str, ...] = ()


EXAMPLES: tuple[Example, ...] = (
    Example("room.yaml", "examples/room.yaml",
            "ROS map_server map of a 3.2 m room (0.05 m cells), with room.pgm",
            ("examples/room.pgm",)),
    Example("room-changes.json", "examples/room-changes.json",
            "changes for `navlab replan` on room.yaml: a box appears in the robot's way"),
    Example("my-world.yaml", "examples/my-world.yaml",
            "simulator scenario: an unmapped box and a person walking across"),
    Example("arena.map", "arena.map", "MovingAI's arena map (49 x 49)"),
    Example("arena.map.scen", "arena.map.scen",
            "its 130 scenario lines with published optimal lengths"),
)


def names() -> list[str]:
    """The example names, in the order of :data:`EXAMPLES`."""
    return [e.name for e in EXAMPLES]


def _data(where: str) -> Path:
    return Path(str(resources.files("navlab") / "data" / where))


def _get(name: str) -> Example:
    for e in EXAMPLES:
        if e.name == name:
            return e
    from difflib import get_close_matches

    close = get_close_matches(name, names(), n=1)
    hint = f"; did you mean {close[0]!r}?" if close else ""
    raise InvalidOption(f"no example named {name!r}{hint} (examples: {', '.join(names())})")


def path(name: str) -> Path:
    """The installed path of example ``name`` (read it there; copy it to edit it).

    Raises
    ------
    InvalidOption
        No example has that name (the message suggests the nearest).

    Examples
    --------
    >>> path("arena.map").read_text().splitlines()[0]
    'type octile'
    """
    return _data(_get(name).where)


def copy(folder: str | Path, *, overwrite: bool = False) -> list[Path]:
    """Copy every example (with its companions) into ``folder``; return the new paths.

    ``folder`` is created if needed. Files already there are kept unless
    ``overwrite``; the check is made for every file before anything is copied, so a
    refused copy leaves ``folder`` as it was.

    Raises
    ------
    InvalidOption
        ``folder`` is a file, cannot be created, or holds a file of the same name
        (without ``overwrite``).
    """
    dest = Path(folder)
    if dest.exists() and not dest.is_dir():
        raise InvalidOption(f"{dest}: is a file, not a folder")
    plan = [(_data(w), dest / Path(w).name)
            for e in EXAMPLES for w in (e.where, *e.companions)]
    clash = [str(t.name) for _, t in plan if t.exists()]
    if clash and not overwrite:
        raise InvalidOption(f"{dest}: already has {', '.join(clash)} (give --force to "
                            "overwrite)")
    try:
        dest.mkdir(parents=True, exist_ok=True)
        for src, target in plan:
            shutil.copyfile(src, target)
    except OSError as exc:
        raise InvalidOption(f"{dest}: cannot copy the examples there: "
                            f"{exc.strerror or exc}") from None
    return [t for _, t in plan]
