"""Configuration space of a round robot: inflation, clearance, safety costs, objectives.

* :func:`inflate` blocks every cell within the robot radius of an obstacle (exact
  Euclidean distance transform; ROS ``costmap_2d``'s centre-to-centre rule).
* :func:`clearance` is the distance (metres) from each cell to the nearest obstacle.
* :func:`costmap_2d` is ROS's inflation layer (``LETHAL_OBSTACLE`` 254,
  ``INSCRIBED_INFLATED_OBSTACLE`` 253, exponential decay to ``inflation_radius``).
* :class:`CSpace` computes all of these from one distance transform, plus the map the
  planners search for a safety weight.
* :func:`plan_robot` plans for a round robot in cells or metres under the
  ``shortest``, ``balanced`` or ``safest`` objective, and measures the path.
* :class:`ValidityChecker` answers "may the robot's centre be here / drive this
  segment?" for every continuous planner (any-angle, sampling, roadmaps).
"""

from navlab.cspace.clearance import clearance, clearance_cells
from navlab.cspace.costmap import (
    DEFAULT_COST_SCALING_FACTOR,
    DEFAULT_INFLATION_RADIUS,
    FREE_SPACE,
    INSCRIBED_INFLATED_OBSTACLE,
    LETHAL_OBSTACLE,
)
from navlab.cspace.inflate import inflate
from navlab.cspace.objectives import (
    DEFAULT_SAFETY_WEIGHT,
    OBJECTIVES,
    RobotPlan,
    bottleneck_clearance,
    plan_in_space,
    plan_robot,
)
from navlab.cspace.space import CSpace, costmap_2d
from navlab.cspace.validity import ValidityChecker

__all__ = [
    "DEFAULT_COST_SCALING_FACTOR",
    "DEFAULT_INFLATION_RADIUS",
    "DEFAULT_SAFETY_WEIGHT",
    "FREE_SPACE",
    "INSCRIBED_INFLATED_OBSTACLE",
    "LETHAL_OBSTACLE",
    "OBJECTIVES",
    "CSpace",
    "RobotPlan",
    "ValidityChecker",
    "bottleneck_clearance",
    "clearance",
    "clearance_cells",
    "costmap_2d",
    "inflate",
    "plan_in_space",
    "plan_robot",
]
