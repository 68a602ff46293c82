name: parallel-parking
description: >
  Parallel parking. A car 1 m long and 0.5 m wide (turning no tighter than 0.93 m)
  drives along an 8 x 4 m street and parks between two parked cars in a 2 m gap
  against the kerb: it must back into the gap, and touch neither car nor the kerb.
map:
  room: [8.0, 4.0]
  resolution: 0.05
  walls:
    - [0.0, 0.0, 8.0, 0.5]    # the kerb
    - [0.5, 0.5, 2.0, 1.0]    # the car behind the gap
    - [4.0, 0.5, 5.5, 1.0]    # the car in front of it
robot: {kind: car, length: 1.0, width: 0.5, rear_overhang: 0.2, wheelbase: 0.65,
        max_steer_deg: 35, max_speed: 0.5, max_reverse_speed: 0.3, max_accel: 0.5}
start: [1.0, 2.2]
heading_deg: 0
goal: [2.45, 0.82]
goal_heading_deg: 0
goal_tolerance: 0.1
heading_tolerance_deg: 10
planner: {name: hybrid-astar, margin: 0.04, turn_margin: 0.05}
controller: {name: pure-pursuit}
sim: {dt: 0.05, time_limit: 60}
