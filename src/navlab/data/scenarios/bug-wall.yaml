name: bug-wall
description: >
  Bug2 beats Bug1 on path length: one long wall the map does not show stands across
  the straight line to the goal in a 12 x 8 m room. Bug2 follows it only to the far
  side of the line; Bug1 goes all the way round it first, then back to the point
  closest to the goal.
map:
  room: [12.0, 8.0]
  resolution: 0.1
world:
  add:
    - box: [5.5, 1.5, 6.5, 6.5]
robot: {kind: diff-drive, radius: 0.2, max_speed: 0.6, max_omega: 1.5, max_accel: 0.8, max_alpha: 3.0}
start: [1.5, 4.0]
heading_deg: 0
goal: [10.5, 4.0]
sensor: {beams: 360, fov_deg: 360, max_range: 4.0, noise_std: 0.01}
planner: {name: none}
controller: {name: bug1}
sim: {dt: 0.1, time_limit: 200}
