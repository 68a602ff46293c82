name: four-robots
description: >
  Four robots cross a 9 x 9 m room to the opposite corners at once, each with a
  navigation stack of its own (A* + ORCA, tracked obstacles) and seeing the others
  only through its lidar; two people walk across the middle as well. Every robot's
  straight line passes the centre at about the same time: all four must reach their
  goals without touching one another or the people. (With `--controller dwa` they
  give way to one another until some are stuck: each waits for the others to pass.)
map:
  room: [9.0, 9.0]
  resolution: 0.1
world:
  moving:
    - {radius: 0.25, waypoints: [[1.0, 4.5], [8.0, 4.5]], speed: 0.35, mode: bounce, start_time: 2.0}
    - {radius: 0.25, waypoints: [[4.5, 8.2], [4.5, 0.8]], speed: 0.3, mode: bounce, start_time: 4.0}
robot: {kind: diff-drive, radius: 0.2, max_speed: 0.5, max_omega: 1.5, max_accel: 0.8, max_alpha: 3.0}
start: [1.0, 1.0]
heading_deg: 45
goal: [8.0, 8.0]
sensor: {beams: 360, fov_deg: 360, max_range: 4.0, noise_std: 0.01}
planner: {name: astar, margin: 0.1}
controller: {name: orca}
sim: {dt: 0.1, time_limit: 90}
robots:
  - {start: [8.0, 8.0], heading_deg: -135, goal: [1.0, 1.0]}
  - {start: [8.0, 1.0], heading_deg: 135, goal: [1.0, 8.0]}
  - {start: [1.0, 8.0], heading_deg: -45, goal: [8.0, 1.0]}
