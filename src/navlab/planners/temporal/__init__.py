"""Planning in time: paths among moving obstacles whose trajectories are known.

:mod:`navlab.planners.temporal.sipp` is Safe Interval Path Planning (Phillips and
Likhachev, ICRA 2011) on the occupancy grid (``from navlab.planners.temporal.sipp import
sipp``). It is not in the planner registry: the registry's planners answer a static
:class:`~navlab.core.problem.Problem` and are compared on static suites, while SIPP
needs the obstacles' trajectories and answers with arrival times; ``navlab plan -a
sipp`` and the navigator's ``planner: {name: sipp}`` call it directly.
"""
