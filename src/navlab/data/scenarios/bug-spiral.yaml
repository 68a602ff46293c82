name: bug-spiral
description: >
  Bug2's leave rule leads it further than Bug1 (the classic counter-example): a square
  spiral wall the map does not show, 14 x 14 m, with the goal at its heart. The
  straight line from the start crosses the spiral's rings again and again. Bug1
  follows the boundary and meets the goal on its way round; Bug2 leaves at every
  crossing closer to the goal, strikes the next ring and is led round the corridor
  once more from there.
map:
  room: [14.0, 14.0]
  resolution: 0.1
world:
  add:
    - box: [6.9, 6.9, 8.3, 7.1]
    - box: [8.1, 6.9, 8.3, 8.3]
    - box: [5.7, 8.1, 8.3, 8.3]
    - box: [5.7, 5.7, 5.9, 8.3]
    - box: [5.7, 5.7, 9.5, 5.9]
    - box: [9.3, 5.7, 9.5, 9.5]
    - box: [4.5, 9.3, 9.5, 9.5]
    - box: [4.5, 4.5, 4.7, 9.5]
robot: {kind: diff-drive, radius: 0.2, max_speed: 0.6, max_omega: 1.5, max_accel: 0.8, max_alpha: 3.0}
start: [0.8, 7.3]
heading_deg: 0
goal: [7.6, 7.45]
sensor: {beams: 360, fov_deg: 360, max_range: 4.0, noise_std: 0.01}
planner: {name: none}
controller: {name: bug2}
sim: {dt: 0.1, time_limit: 300}
