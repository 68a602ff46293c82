name: crossing-timed
description: >
  A person crossing the robot's straight line at right angles, timed to meet it. In a
  12 x 8 m hall the robot drives from (1.2, 4) to (10.8, 4); a person (a 0.3 m disc)
  walks up the hall at 0.45 m/s (0.75 of the robot's top speed) and reaches the
  crossing point (6, 4) at 8.4 s, just when the robot would be there had it driven
  straight at full speed. A good controller sees the person coming, slows or turns to
  pass behind, never touches them, and still reaches the goal.
map:
  room: [12.0, 8.0]
  resolution: 0.1
world:
  moving:
    # at the crossing point at 0.6 + 3.5 / 0.45 = 8.4 s; the robot, from rest at
    # 0.8 m/s^2 up to 0.6 m/s, covers the 4.8 m in 0.75 + 4.575 / 0.6 = 8.4 s
    - {radius: 0.3, waypoints: [[6.0, 0.5], [6.0, 4.0], [6.0, 7.5]], speed: 0.45, mode: stop,
       start_time: 0.6}
robot: {kind: diff-drive, radius: 0.2, max_speed: 0.6, max_omega: 1.5, max_accel: 0.8, max_alpha: 3.0}
start: [1.2, 4.0]
heading_deg: 0
goal: [10.8, 4.0]
sensor: {beams: 360, fov_deg: 360, max_range: 4.0, noise_std: 0.01}
planner: {name: astar, margin: 0.1}
controller: {name: dwa}
sim: {dt: 0.1, time_limit: 60}
