"""
Parking a car
=============

A car has three degrees of freedom, (x, y, theta), and cannot turn on the spot: its
path must bend no tighter than its least turning radius, and a tight slot needs it to
back in. Here a car 1 m x 0.5 m (the pose point is the middle of its rear axle,
turning no tighter than 0.93 m) parks between two parked cars.

First the curves without obstacles: Dubins (forward only) and Reeds-Shepp (forward and
in reverse) between the start and the goal pose. Then Hybrid A* (Dolgov et al. 2008)
on the street's map, its footprint tested exactly against the map's squares. Last the
simulator drives it with pure pursuit: segment by segment, stopping at each cusp.
"""

# %%
import math

import navlab
from navlab.curves import dubins, reeds_shepp
from navlab.sim.car import drive_car
from navlab.sim.scenario import load_any
from navlab.viz import plot_result
from navlab.viz.car import plot_car_run

scen = load_any("builtin:parallel-parking")
grid = scen.known
res = grid.resolution
start = (*grid.world_to_point(scen.start).tolist(), scen.heading)          # cells
goal = (*grid.world_to_point(scen.goal).tolist(), scen.goal_heading)
radius = scen.robot.min_turn_radius / res                                   # cells

# the curves work in a frame with y up: the rows grow downwards
up = [(start[0], -start[1], start[2]), (goal[0], -goal[1], goal[2])]
for name, curve in (("Dubins", dubins), ("Reeds-Shepp", reeds_shepp)):
    c = curve(*up, radius)
    print(f"{name:12s} {c.word:6s} {c.length * res:5.2f} m  "
          + " ".join(f"{k}{s * res:+.2f}" for k, s in c.segments if s))

# %%
# Hybrid A* on the street. The footprint is given in cells (metres / resolution); the
# picture draws the body along the path, the reverse parts dashed, the cusps.
footprint = scen.robot.footprint.scaled(1 / res)
r = navlab.plan(grid, tuple(round(v) for v in start[:2]), tuple(round(v) for v in goal[:2]),
                "hybrid-astar", start_pose=start, goal_pose=goal, min_turn_radius=radius,
                footprint=footprint)
print(f"hybrid-astar: {r.status.value}, {r.stats['arc_length'] * res:.2f} m, "
      f"{len(r.cusps)} cusps, {r.expanded} expansions, {r.time_ms:.0f} ms")
fig = plot_result(grid, r, view="full")

# %%
# The simulator: the car plans with its body grown by a few centimetres (slack for
# the tracker), then drives; every period's motion is tested against the true world.
run = drive_car(scen)
print(f"{run.reason} after {run.time_s:.1f} s: {run.length_m:.2f} m driven, "
      f"{run.cusps_driven} cusps, {run.collisions} collisions, final pose "
      f"{run.position_error_m * 100:.1f} cm and {run.heading_error_deg:.1f} deg off")
assert run.success and run.collisions == 0
fig = plot_car_run(scen, run)
print(f"least clearance of the body: {run.min_clearance_m * 100:.1f} cm; "
      f"turning radius {scen.robot.min_turn_radius:.2f} m = {math.degrees(scen.robot.max_steer):.0f}"
      " deg of steering")
