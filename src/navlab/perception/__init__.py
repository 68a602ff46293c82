"""What the robot makes of its sensors: the map it knows (:class:`KnownMap`).

:class:`KnownMap` starts from the robot's prior map and marks the cells its range
scans hit (and clears those they pass through, where allowed): the map the navigator
plans on and the controllers read. It stands on :mod:`navlab.robot` (the scan) and the
lower layers, below the controllers and the simulator.
"""

from navlab.perception.known_map import KnownMap

__all__ = ["KnownMap"]
