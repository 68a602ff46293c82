# A small world of your own: copy it (`navlab examples --copy DIR`), edit it, and run
#   navlab simulate my-world.yaml
# Every key is checked; the whole format is the docstring of navlab.sim.scenario.
name: my-world
description: >
  An 8 x 4 m room: a box the robot's map does not show, and a person (a 0.3 m disc)
  walking up and down across the robot's way at 0.4 m/s.
map: {room: [8.0, 4.0], resolution: 0.1}      # or {file: room.yaml}, or {ascii: ...}
world:
  add: [{box: [3.8, 0.1, 4.2, 2.6]}]          # metres; not on the map
  moving: [{radius: 0.3, waypoints: [[6, 0.5], [6, 3.5]], speed: 0.4, mode: bounce}]
robot: {kind: diff-drive, radius: 0.2, max_speed: 0.6, max_omega: 1.5, max_accel: 0.8, max_alpha: 3.0}
start: [1.0, 2.0]
heading_deg: 0
goal: [7.0, 2.0]
sensor: {beams: 360, fov_deg: 360, max_range: 4.0, noise_std: 0.01}
planner: {name: astar, margin: 0.1, replanner: scratch}
controller: {name: dwa, params: {objective: classic}}
sim: {dt: 0.1, time_limit: 60}
