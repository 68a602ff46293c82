"""Typed errors for bad input.

"No path" is never an exception: it is a :class:`~navlab.core.result.PlanStatus`.
An exception means the question itself was wrong (a malformed file, a start on an
obstacle, an unknown planner, an option out of range). Every error carries a message
that names the file, line or value at fault, and the exit code the command line uses.

Exit codes of the ``navlab`` command:

====  ==========================================================
0     a path was found (or the command did its job)
1     no path exists between start and goal
2     bad input: a file, option or value is wrong (this module)
3     the search stopped at its budget (expansions or time)
4     ``bench``: a planner that claims optimality missed a published optimum
5     ``bench``: the run could not finish (a worker pool or cluster failed);
      the rows already finished are stored, rerunning resumes
130   interrupted (Ctrl-C)
====  ==========================================================
"""

from __future__ import annotations

from os import PathLike

__all__ = [
    "EXIT_BAD_INPUT",
    "EXIT_BUDGET",
    "EXIT_INTERRUPTED",
    "EXIT_NO_PATH",
    "EXIT_OK",
    "EXIT_RUN_FAILED",
    "EXIT_VERIFY_FAILED",
    "GoalInvalid",
    "InvalidOption",
    "MapFormatError",
    "NavlabError",
    "StartInvalid",
    "UnknownAlgorithm",
]

EXIT_OK = 0
EXIT_NO_PATH = 1
EXIT_BAD_INPUT = 2
EXIT_BUDGET = 3
EXIT_VERIFY_FAILED = 4
EXIT_RUN_FAILED = 5
EXIT_INTERRUPTED = 130


class NavlabError(ValueError):
    """Base class of every navlab input error (exit code 2)."""

    exit_code = EXIT_BAD_INPUT


class MapFormatError(NavlabError):
    """A map or scenario file that cannot be read.

    Parameters
    ----------
    path : str or PathLike
        The file at fault.
    message : str
        What is wrong.
    line : int, optional
        1-based line number in the file, when the fault has one.

    Examples
    --------
    >>> str(MapFormatError("maps/a.map", "expected 'height H'", line=2))
    "maps/a.map:2: expected 'height H'"
    """

    def __init__(self, path: str | PathLike[str], message: str, line: int | None = None):
        self.path = str(path)
        self.line = line
        self.reason = message
        where = f"{self.path}:{line}" if line is not None else self.path
        super().__init__(f"{where}: {message}")


class InvalidOption(NavlabError):
    """An option value out of range or of the wrong kind (``weight=0.5``)."""


class UnknownAlgorithm(InvalidOption):
    """A planner name that the registry does not know."""


class _EndpointInvalid(NavlabError):
    role = "endpoint"

    def __init__(self, cell: tuple[int, int], reason: str):
        self.cell = (int(cell[0]), int(cell[1]))
        self.reason = reason
        super().__init__(f"{self.role} {self.cell[0]},{self.cell[1]} {reason}")


class StartInvalid(_EndpointInvalid):
    """The start cell is outside the map or blocked."""

    role = "start"


class GoalInvalid(_EndpointInvalid):
    """The goal cell is outside the map or blocked."""

    role = "goal"
