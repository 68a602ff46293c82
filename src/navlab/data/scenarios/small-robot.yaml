name: small-robot
description: >
  A small real robot among people: a TurtleBot3-Burger-like base (a 0.105 m disc,
  0.22 m/s, 2.84 rad/s, a 360-beam lidar reading 0.12 to 3.5 m) crossing a 6 x 5 m
  room with a table and a cabinet in it, while three people walk about at 0.12-0.17
  m/s, nearly as fast as the robot itself. A good controller reaches the far corner
  without touching anyone or the furniture, letting the people pass when they come
  its way.
map:
  room: [6.0, 5.0]
  resolution: 0.05
  walls:
    - [2.0, 1.6, 3.2, 2.4]    # a table
    - [4.4, 4.4, 5.95, 4.95]  # a cabinet along the top wall
    - [0.05, 3.4, 0.6, 4.4]   # a shelf by the left wall
world:
  moving:
    - {radius: 0.25, waypoints: [[4.5, 0.6], [4.5, 3.8]], speed: 0.15, mode: bounce}
    - {radius: 0.25, waypoints: [[1.2, 4.3], [3.8, 3.0], [1.2, 2.9]], speed: 0.17, mode: loop,
       start_time: 1.0}
    - {radius: 0.2, waypoints: [[5.4, 2.6], [3.6, 1.0]], speed: 0.12, mode: bounce, start_time: 2.0}
robot: {kind: diff-drive, radius: 0.105, max_speed: 0.22, max_omega: 2.84, max_accel: 1.0, max_alpha: 3.2}
start: [0.5, 0.5]
heading_deg: 30
goal: [5.4, 3.8]
goal_tolerance: 0.1
sensor: {beams: 360, fov_deg: 360, min_range: 0.12, max_range: 3.5, noise_std: 0.01}
planner: {name: astar, margin: 0.05}
controller: {name: dwa}
sim: {dt: 0.1, time_limit: 120, stuck_time: 15.0}
