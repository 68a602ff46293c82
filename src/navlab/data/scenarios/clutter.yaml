name: clutter
description: >
  A cluttered field of small obstacles the map does not show, 12 x 6 m: 0.3 m posts
  on a staggered lattice about 1.5 m apart (jittered), between the robot and the
  goal. VFH+ and the Nearness Diagram thread the gaps; a potential field, pushed back
  by the posts ahead, stalls in front of them (a local minimum). Run alone; give
  --planner astar for the navigator.
map:
  room: [12.0, 6.0]
  resolution: 0.1
world:
  add:
    - disc: [2.9, 0.74, 0.15]
    - disc: [3.07, 2.32, 0.15]
    - disc: [2.9, 3.78, 0.15]
    - disc: [2.99, 5.22, 0.15]
    - disc: [4.36, 1.46, 0.15]
    - disc: [4.28, 3.05, 0.15]
    - disc: [4.29, 4.57, 0.15]
    - disc: [5.67, 0.91, 0.15]
    - disc: [5.56, 2.34, 0.15]
    - disc: [5.66, 3.75, 0.15]
    - disc: [5.49, 5.41, 0.15]
    - disc: [6.87, 1.51, 0.15]
    - disc: [7.01, 3.07, 0.15]
    - disc: [6.91, 4.62, 0.15]
    - disc: [8.11, 0.85, 0.15]
    - disc: [8.19, 2.2, 0.15]
    - disc: [8.26, 3.9, 0.15]
    - disc: [8.15, 5.33, 0.15]
    - disc: [9.48, 1.61, 0.15]
    - disc: [9.58, 2.98, 0.15]
    - disc: [9.6, 4.59, 0.15]
robot: {kind: diff-drive, radius: 0.2, max_speed: 0.6, max_omega: 1.5, max_accel: 0.8, max_alpha: 3.0}
start: [1.0, 3.0]
heading_deg: 0
goal: [11.0, 3.0]
sensor: {beams: 360, fov_deg: 360, max_range: 4.0, noise_std: 0.01}
planner: {name: none}
controller: {name: vfh}
sim: {dt: 0.1, time_limit: 90}
