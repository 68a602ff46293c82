"""Configuration space of a round robot: inflation, clearance, safety costs, potential fields.

* :func:`inflate` blocks every cell within the robot radius of an obstacle (exact
  Euclidean distance transform; ROS ``costmap_2d``'s centre-to-centre rule).
* :func:`clearance` is the distance (metres) from each cell to the nearest obstacle.
* :func:`costmap_2d` is ROS's inflation layer (``LETHAL_OBSTACLE`` 254,
  ``INSCRIBED_INFLATED_OBSTACLE`` 253, exponential decay to ``inflation_radius``).
* :class:`CSpace` computes all of these from one distance transform, plus the map the
  planners search for a safety weight.
* :mod:`navlab.cspace.potential` is the potential field (Khatib's attractive and
  repulsive potentials, their gradient, descent and the local-minimum test) that the
  ``potential-field`` planner and the ``potential`` controller both use.
* :func:`heading_slices` is the C-space of any footprint (disc, rectangle, polygon)
  in ``K`` heading slices, for (x, y, theta) planning.
* :class:`ValidityChecker` answers "may the robot's centre be here / drive this
  segment?" for every continuous planner (any-angle, sampling, roadmaps).

Planning for a round robot under an objective (``shortest``, ``balanced``,
``safest``) uses these and the planners: :func:`navlab.planners.objectives.plan_robot`.
"""

from navlab.cspace.clearance import clearance, clearance_cells
from navlab.cspace.costmap import (
    DEFAULT_COST_SCALING_FACTOR,
    DEFAULT_INFLATION_RADIUS,
    FREE_SPACE,
    INSCRIBED_INFLATED_OBSTACLE,
    LETHAL_OBSTACLE,
)
from navlab.cspace.headings import HeadingSlices, heading_slices
from navlab.cspace.inflate import inflate
from navlab.cspace.space import CSpace, costmap_2d
from navlab.cspace.validity import ValidityChecker

__all__ = [
    "DEFAULT_COST_SCALING_FACTOR",
    "DEFAULT_INFLATION_RADIUS",
    "FREE_SPACE",
    "INSCRIBED_INFLATED_OBSTACLE",
    "LETHAL_OBSTACLE",
    "CSpace",
    "HeadingSlices",
    "ValidityChecker",
    "clearance",
    "clearance_cells",
    "costmap_2d",
    "heading_slices",
    "inflate",
]
