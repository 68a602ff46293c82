name: clutter
description: >
  A field of small round obstacles the map does not show, 12 x 6 m: 0.3 m posts on a
  staggered 1.1 m lattice, jittered, between the robot and the goal. VFH+ and the
  Nearness Diagram thread the gaps; a potential field is pushed back by the posts on
  either side of a gap and oscillates or stalls in front of it.
map:
  room: [12.0, 6.0]
  resolution: 0.1
world:
  add:
    - disc: [2.88, 0.62, 0.15]
    - disc: [3.09, 1.82, 0.15]
    - disc: [2.88, 2.88, 0.15]
    - disc: [2.99, 3.9, 0.15]
    - disc: [3.07, 4.98, 0.15]
    - disc: [4.07, 1.26, 0.15]
    - disc: [4.08, 2.38, 0.15]
    - disc: [4.17, 3.59, 0.15]
    - disc: [4.04, 4.59, 0.15]
    - disc: [5.26, 0.64, 0.15]
    - disc: [5.05, 1.94, 0.15]
    - disc: [5.14, 2.84, 0.15]
    - disc: [5.32, 4.03, 0.15]
    - disc: [5.19, 5.18, 0.15]
    - disc: [6.16, 1.31, 0.15]
    - disc: [6.26, 2.23, 0.15]
    - disc: [6.35, 3.58, 0.15]
    - disc: [6.21, 4.59, 0.15]
    - disc: [7.34, 0.77, 0.15]
    - disc: [7.47, 1.72, 0.15]
    - disc: [7.5, 2.95, 0.15]
    - disc: [7.45, 4.1, 0.15]
    - disc: [7.38, 5.18, 0.15]
    - disc: [8.61, 1.13, 0.15]
    - disc: [8.6, 2.32, 0.15]
    - disc: [8.49, 3.34, 0.15]
    - disc: [8.56, 4.49, 0.15]
robot: {kind: diff-drive, radius: 0.2, max_speed: 0.6, max_omega: 1.5, max_accel: 0.8, max_alpha: 3.0}
start: [1.0, 3.0]
heading_deg: 0
goal: [11.0, 3.0]
sensor: {beams: 360, fov_deg: 360, max_range: 4.0, noise_std: 0.01}
planner: {name: astar, margin: 0.1}
controller: {name: vfh}
sim: {dt: 0.1, time_limit: 90}
