r"""Velocity-space controllers: velocity obstacles (``vo``) and ORCA (``orca``).

Both choose the robot's next velocity in *velocity space*, against discs that move at
constant velocity (the navigator's predictions, ``Observation.moving``) and the
static obstacles near the robot (zero-velocity discs of radius 0: the nearest point
of each blocked cell of the known map, or the scan's returns).

* :mod:`~navlab.local.velocity.geometry`: the truncated velocity obstacle of a
  (growing) disc, the time to collision of a relative velocity and the ORCA
  half-plane (compiled);
* :mod:`~navlab.local.velocity.lp`: the small linear programs of ORCA (a disc of
  speeds and half-planes; the 3-D program that minimises the largest penetration
  when they have no common point);
* :mod:`~navlab.local.velocity.common`: what both controllers share: the
  neighbours, the preferred velocity, the map from a chosen velocity to a command
  the robot can follow (differential drive or holonomic), the safety guard;
* :mod:`~navlab.local.velocity.vo` (Fiorini and Shiller 1998) and
  :mod:`~navlab.local.velocity.orca` (van den Berg, Guy, Lin and Manocha 2011): the
  controllers.
"""
