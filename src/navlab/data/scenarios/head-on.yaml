name: head-on
description: >
  A person walking head-on down a corridor 2 m wide. The robot drives the 12 m from
  one end to the other along the middle; a person (a 0.25 m disc) walks the other way
  along the middle at 0.4 m/s and keeps to the line, paying the robot no attention.
  There is room for both: a good controller keeps to one side early, passes the
  person without touching them or the walls, and reaches the goal.
map:
  room: [14.0, 2.2]           # 2.0 m between the walls
  resolution: 0.1
world:
  moving:
    - {radius: 0.25, waypoints: [[11.0, 1.1], [0.45, 1.1]], speed: 0.4, mode: stop}
robot: {kind: diff-drive, radius: 0.2, max_speed: 0.6, max_omega: 1.5, max_accel: 0.8, max_alpha: 3.0}
start: [1.0, 1.1]
heading_deg: 0
goal: [13.0, 1.1]
sensor: {beams: 360, fov_deg: 360, max_range: 4.0, noise_std: 0.01}
planner: {name: astar, margin: 0.1}
controller: {name: dwa}
sim: {dt: 0.1, time_limit: 60}
