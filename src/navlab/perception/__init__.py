"""What the robot makes of its sensors: the map it knows, the obstacles that move.

:class:`KnownMap` starts from the robot's prior map and marks the cells its range
scans hit (and clears those they pass through, where allowed): the map the navigator
plans on and the controllers read. :class:`Tracker` (:mod:`navlab.perception.tracking`)
follows the obstacles in the scans that the prior map does not explain, as discs with
a velocity. It stands on :mod:`navlab.robot` (the scan) and the lower layers, below the
controllers and the simulator.

The tracker's names are imported on first use (:mod:`navlab.core.lazy`): they need
SciPy's spatial, sparse-graph and optimisation modules, which the known map does not.
"""

from typing import TYPE_CHECKING

from navlab.core.lazy import lazy_exports
from navlab.perception.known_map import KnownMap

if TYPE_CHECKING:
    from navlab.perception.tracking import Track, Tracker

_EXPORTS = {
    "Track": "navlab.perception.tracking",
    "Tracker": "navlab.perception.tracking",
}
__getattr__, __dir__ = lazy_exports(globals(), _EXPORTS)

__all__ = ["KnownMap", "Track", "Tracker"]
