name: garage
description: >
  Reverse into a garage. The car (1 x 0.5 m) backs into a garage 0.9 m wide and 1.8 m
  deep at the top of a 6 x 5 m yard, so that it can drive out forwards; the garage's
  walls leave 0.2 m on each side.
map:
  room: [6.0, 5.0]
  resolution: 0.05
  walls:
    - [2.5, 3.2, 2.55, 5.0]   # the garage's left wall
    - [3.45, 3.2, 3.5, 5.0]   # and its right wall
robot: {kind: car, length: 1.0, width: 0.5, rear_overhang: 0.2, wheelbase: 0.65,
        max_steer_deg: 35, max_speed: 0.5, max_reverse_speed: 0.3, max_accel: 0.5}
start: [1.0, 1.2]
heading_deg: 0
goal: [3.0, 4.55]
goal_heading_deg: -90
goal_tolerance: 0.1
heading_tolerance_deg: 10
planner: {name: hybrid-astar, margin: 0.03, turn_margin: 0.1}
controller: {name: pure-pursuit}
sim: {dt: 0.05, time_limit: 60}
