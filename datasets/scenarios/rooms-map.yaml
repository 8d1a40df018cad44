# The world from a ROS map_server grid map (datasets/maps/rooms.yaml) instead of shapes:
# two rooms joined by a door, a box and a pillar.
name: rooms-map
description: "A grid map world: two rooms and a door, from a ROS map_server map"
dt: 0.02
duration: 90
seed: 1
arena: {xmin: 0, ymin: 0, xmax: 6, ymax: 4}
maps: [../maps/rooms.yaml]
robot: {axle_length: 0.2, wheel_radius: 0.03, body_radius: 0.1, max_wheel_speed: 0.4, max_wheel_accel: 2.0}
sensor: {rays: 16, fov_deg: 360, max_range: 0.8}
controller: {type: smc, v_max: 0.3}
robots:
  - name: agent
    start: {x: 0.5, y: 0.5, yaw_deg: 45}
    goal: {x: 5.5, y: 1.0}
