name: overtake
description: >
  A slower person ahead in a corridor 2.6 m wide, going the same way. The person (a
  0.25 m disc) starts 3 m ahead of the robot and walks down the middle at 0.2 m/s to
  the far end; the robot's goal is 12 m down the corridor. Trailing them there would
  take about 50 s; a good controller passes them with a gap (they never step aside),
  touches neither them nor the walls, and arrives well before that.
map:
  room: [16.0, 2.8]           # 2.6 m between the walls
  resolution: 0.1
world:
  moving:
    - {radius: 0.25, waypoints: [[4.0, 1.4], [15.5, 1.4]], speed: 0.2, mode: stop}
robot: {kind: diff-drive, radius: 0.2, max_speed: 0.6, max_omega: 1.5, max_accel: 0.8, max_alpha: 3.0}
start: [1.0, 1.4]
heading_deg: 0
goal: [13.0, 1.4]
sensor: {beams: 360, fov_deg: 360, max_range: 4.0, noise_std: 0.01}
planner: {name: astar, margin: 0.1}
controller: {name: dwa}
sim: {dt: 0.1, time_limit: 90}
