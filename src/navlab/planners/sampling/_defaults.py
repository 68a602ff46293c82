"""The sampling planners' defaults, shared by the 2D planners and their (x, y, theta) ones.

:mod:`navlab.planners.sampling.rrt`, :mod:`~navlab.planners.sampling.prm` and
:mod:`navlab.planners.pose.sampling` each import this, not one another's constants.
"""

from __future__ import annotations

from typing import Any

__all__ = ["ANYTIME_ITERATIONS", "DEFAULT_MAX_NODES", "FIRST_PATH_ITERATIONS", "MIN_STEP",
           "POSE_OPTIONS", "STEERINGS", "STEP_FRACTION"]

#: Default iterations of the planners that stop at their first path, and of the anytime
#: ones, when no time limit is given (with a time limit, all run until it).
FIRST_PATH_ITERATIONS = 20000
ANYTIME_ITERATIONS = 3000
#: The default motion range (``step="auto"``): this fraction of the map's diagonal, at
#: least :data:`MIN_STEP` cells. (OMPL's default is 0.2 of the space's extent, which on
#: room and maze maps makes almost every motion hit a wall.)
STEP_FRACTION = 0.05
MIN_STEP = 2.0
#: ``steering``: straight segments (a point), or a car's curves in (x, y, theta)
STEERINGS = ("straight", "dubins", "reeds-shepp")
#: the (x, y, theta) options, used with ``steering`` dubins or reeds-shepp (default None)
POSE_OPTIONS: dict[str, Any] = {"footprint": None, "min_turn_radius": None,
                                "start_heading": None, "goal_heading": None,
                                "start_pose": None, "goal_pose": None, "check_step": None}
#: PRM: the most vertices a query may grow a roadmap to by default
DEFAULT_MAX_NODES = 32000
