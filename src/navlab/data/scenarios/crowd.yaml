name: crowd
description: >
  Ten people walking about a 10 x 10 m room. The robot crosses it corner to corner;
  the people (discs of 0.2-0.3 m) walk their own routes back and forth or round and
  round at 0.25-0.45 m/s, through each other and paying the robot no attention,
  across its way from every side. A good controller crosses the room without
  touching anyone and reaches the goal.
map:
  room: [10.0, 10.0]
  resolution: 0.1
world:
  moving:
    - {radius: 0.25, waypoints: [[8.5, 3.0], [1.5, 3.0]], speed: 0.4, mode: bounce}
    - {radius: 0.25, waypoints: [[5.0, 8.5], [5.0, 1.5]], speed: 0.35, mode: bounce, start_time: 0.5}
    - {radius: 0.3, waypoints: [[8.0, 8.0], [2.5, 2.5]], speed: 0.3, mode: bounce}
    - {radius: 0.25, waypoints: [[3.5, 6.5], [6.5, 6.5], [6.5, 3.5], [3.5, 3.5]], speed: 0.4,
       mode: loop, start_time: 1.0}
    - {radius: 0.2, waypoints: [[1.5, 8.5], [8.5, 1.5]], speed: 0.45, mode: bounce}
    - {radius: 0.25, waypoints: [[9.0, 5.0], [6.0, 9.0]], speed: 0.3, mode: bounce, start_time: 1.5}
    - {radius: 0.25, waypoints: [[4.0, 1.0], [4.0, 4.5], [1.0, 4.5]], speed: 0.3, mode: bounce,
       start_time: 0.5}
    - {radius: 0.3, waypoints: [[7.5, 1.0], [9.0, 3.5]], speed: 0.25, mode: bounce}
    - {radius: 0.25, waypoints: [[2.0, 6.0], [2.0, 9.0], [4.0, 9.0]], speed: 0.35, mode: loop,
       start_time: 2.0}
    - {radius: 0.2, waypoints: [[8.5, 7.0], [6.0, 7.5]], speed: 0.3, mode: bounce, start_time: 1.0}
robot: {kind: diff-drive, radius: 0.2, max_speed: 0.6, max_omega: 1.5, max_accel: 0.8, max_alpha: 3.0}
start: [1.0, 1.0]
heading_deg: 45
goal: [9.0, 9.0]
sensor: {beams: 360, fov_deg: 360, max_range: 4.0, noise_std: 0.01}
planner: {name: astar, margin: 0.1}
controller: {name: dwa}
sim: {dt: 0.1, time_limit: 60}
