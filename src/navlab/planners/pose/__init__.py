"""Planners in (x, y, theta): robots with a shape and a heading, cars that cannot turn on the spot.

* ``hybrid-astar`` (:mod:`navlab.planners.pose.hybrid_astar`): Dolgov, Thrun, Montemerlo
  and Diebel's Hybrid A* (2008), continuous poses in (x, y, theta) cells, arcs at the
  least turning radius, analytic expansion with a Reeds-Shepp or Dubins curve.

Poses are ``(x, y, theta)`` in continuous cell coordinates, ``theta`` in radians
counter-clockwise as the map is drawn (:mod:`navlab.geometry.footprint`). What the
planners share (the options, the footprint's collision test along a motion, the
result's poses and directions) is in :mod:`navlab.planners.pose._common`.
"""
