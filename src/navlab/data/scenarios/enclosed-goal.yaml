name: enclosed-goal
description: >
  A goal that cannot be reached: it lies inside a closed 3 x 3 m box (walls 0.2 m)
  that the map does not show, in a 12 x 8 m room. Bug1 goes round the box and finds
  that its point closest to the goal leads back into it; Bug2 comes back to its hit
  point without meeting the start-goal line again. Both stop with "goal unreachable".
map:
  room: [12.0, 8.0]
  resolution: 0.1
world:
  add:
    - box: [6.5, 2.5, 9.5, 2.7]
    - box: [6.5, 5.3, 9.5, 5.5]
    - box: [6.5, 2.5, 6.7, 5.5]
    - box: [9.3, 2.5, 9.5, 5.5]
robot: {kind: diff-drive, radius: 0.2, max_speed: 0.6, max_omega: 1.5, max_accel: 0.8, max_alpha: 3.0}
start: [1.5, 4.0]
heading_deg: 0
goal: [8.6, 4.3]
sensor: {beams: 360, fov_deg: 360, max_range: 4.0, noise_std: 0.01}
planner: {name: none}
controller: {name: bug2}
sim: {dt: 0.1, time_limit: 200}
