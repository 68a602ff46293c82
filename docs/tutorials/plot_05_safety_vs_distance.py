"""
Maximum safety vs minimum distance
==================================

A round robot (radius 0.15 m) crosses a 3 m room with a 0.5 m box at its centre
(:func:`navlab.io.builtin.arena_room`). The *shortest* path hugs the box at exactly the
robot's radius; the *safest* path first finds the widest clearance any path can keep
(its bottleneck), then the shortest path that keeps it. A real robot then wants fewer,
evenly spaced waypoints: the path is simplified (the fewest waypoints with line of
sight), smoothed and resampled, each step checked collision-free against the
inflated map.
"""

# %%
from navlab.io.builtin import arena_room
from navlab.cspace import CSpace
from navlab.planners.objectives import plan_in_space
from navlab.path import postprocess
from navlab.viz import plot_robot_plans

sc = arena_room()
space = CSpace(sc.grid, sc.radius)   # one distance transform, shared by both plans
plans = [plan_in_space(space, sc.start_xy, sc.goal_xy, world=True, objective=o)
         for o in ("shortest", "safest")]
for p in plans:
    m = p.metrics
    print(f"{p.objective:8s} length {m.length_m:.3f} m  min clearance {m.min_clearance_m:.3f} m"
          f"  mean clearance {m.mean_clearance_m:.3f} m")

# %%
# Waypoint thinning for the robot: simplify, smooth, then at least 0.25 m between
# waypoints.
processed = [postprocess(p.result.path, space, shortcut_path=True, smooth=True,
                         min_spacing_m=0.25, grid=p.planning_grid) for p in plans]
for p, out in zip(plans, processed):
    print(f"{p.objective:8s} {len(p.result.path)} cells -> {len(out.points_xy)} waypoints")
fig = plot_robot_plans(plans, processed=processed)
