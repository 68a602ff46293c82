name: doorway
description: >
  Someone coming through the door the robot must pass. Two rooms (12 x 8 m in all)
  are joined by a 1.2 m door in the wall between them; the robot drives from one room
  to the other through it. A person (a 0.25 m disc) walks through the door the other
  way at 0.4 m/s, timed to be in it when the robot would be, had it driven straight
  at full speed. There is no room for both in the door: a good controller waits or
  hangs back while the person comes through, then passes, touching neither the person
  nor the door frame, and reaches the goal.
map:
  room: [12.0, 8.0]
  resolution: 0.1
  walls:
    - [6.0, 0.0, 6.2, 3.4]    # the wall, below the door
    - [6.0, 4.6, 6.2, 8.0]    # and above it
world:
  moving:
    # in the door (6.1, 4) at 7.2 s, when the robot, from rest at 0.8 m/s^2 up to
    # 0.6 m/s, would have covered the 4.1 m from its start to the door
    - {radius: 0.25, waypoints: [[8.7, 5.02], [7.0, 4.0], [6.1, 4.0], [5.2, 4.0], [2.6, 6.4]],
       speed: 0.4, mode: stop}
robot: {kind: diff-drive, radius: 0.2, max_speed: 0.6, max_omega: 1.5, max_accel: 0.8, max_alpha: 3.0}
start: [2.0, 4.0]
heading_deg: 0
goal: [10.0, 4.0]
sensor: {beams: 360, fov_deg: 360, max_range: 4.0, noise_std: 0.01}
planner: {name: astar, margin: 0.1}
controller: {name: dwa}
sim: {dt: 0.1, time_limit: 60}
