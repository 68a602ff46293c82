name: narrow-turn
description: >
  A long robot turning in a corridor. The car (1 x 0.5 m, turning no tighter than
  0.93 m) drives along a corridor 1.2 m wide and round a right-angle corner into
  another; at the corner its body sweeps nearly the whole width.
map:
  room: [6.0, 6.0]
  resolution: 0.05
  walls:
    - [0.0, 1.7, 4.3, 6.0]    # the inside of the L
    - [5.5, 0.0, 6.0, 6.0]    # the outer wall of the second corridor
robot: {kind: car, length: 1.0, width: 0.5, rear_overhang: 0.2, wheelbase: 0.65,
        max_steer_deg: 35, max_speed: 0.5, max_reverse_speed: 0.3, max_accel: 0.5}
start: [0.8, 1.0]
heading_deg: 0
goal: [4.9, 4.6]
goal_heading_deg: 90
goal_tolerance: 0.1
heading_tolerance_deg: 10
planner: {name: hybrid-astar, margin: 0.03, turn_margin: 0.1}
controller: {name: pure-pursuit}
sim: {dt: 0.05, time_limit: 60}
