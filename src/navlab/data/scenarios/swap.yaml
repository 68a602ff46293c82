name: swap
description: >
  Two robots swap places across an 8 x 5 m room, each with a navigation stack of its
  own (A* + DWA, tracked obstacles). Each sees the other only through its lidar, as
  something that moves; neither knows where the other means to go. Driven straight,
  they would meet head-on in the middle: both must give way to reach their goals
  without touching.
map:
  room: [8.0, 5.0]
  resolution: 0.1
robot: {kind: diff-drive, radius: 0.2, max_speed: 0.5, max_omega: 1.5, max_accel: 0.8, max_alpha: 3.0}
start: [1.0, 2.5]
heading_deg: 0
goal: [7.0, 2.5]
sensor: {beams: 360, fov_deg: 360, max_range: 4.0, noise_std: 0.01}
planner: {name: astar, margin: 0.1}
controller: {name: dwa}
sim: {dt: 0.1, time_limit: 60}
robots:
  - {name: robot-2, start: [7.0, 2.5], heading_deg: 180, goal: [1.0, 2.5]}
