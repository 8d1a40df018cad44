# Several robots in one world, each an obstacle to the others: four robots cross the arena to
# the opposite side, all through its centre, around a central obstacle.
name: crossing
description: "Four robots swap sides through the centre; each is an obstacle to the others"
dt: 0.02
duration: 90
seed: 1
arena: {xmin: 0, ymin: 0, xmax: 5, ymax: 5}
obstacles:
  - {type: circle, x: 2.5, y: 2.5, radius: 0.3}
robot: {axle_length: 0.2, wheel_radius: 0.03, body_radius: 0.1, max_wheel_speed: 0.4, max_wheel_accel: 2.0}
sensor: {rays: 16, fov_deg: 360, max_range: 0.8}
controller: {type: smc, v_max: 0.3}
robots:
  - {name: west, start: {x: 0.5, y: 2.4, yaw_deg: 0}, goal: {x: 4.5, y: 2.6}}
  - {name: east, start: {x: 4.5, y: 2.6, yaw_deg: 180}, goal: {x: 0.5, y: 2.4}}
  - {name: south, start: {x: 2.6, y: 0.5, yaw_deg: 90}, goal: {x: 2.4, y: 4.5}}
  - {name: north, start: {x: 2.4, y: 4.5, yaw_deg: -90}, goal: {x: 2.6, y: 0.5}, robot: {body_radius: 0.12}}
