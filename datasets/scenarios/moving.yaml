# Fig. 8: four moving obstacles MO1..MO4 cross the way from S to T.
name: moving
description: "Paper Fig. 8: four moving obstacles crossing from S to T"
dt: 0.02
duration: 90
seed: 1
arena: {xmin: 0, ymin: 0, xmax: 6, ymax: 4}
moving_obstacles:
  - {type: circle, radius: 0.18, path: [[1.5, 3.5], [1.5, 0.5]], speed: 0.15, mode: back-and-forth}   # MO1
  - {type: box, size_x: 0.35, size_y: 0.35, path: [[2.7, 0.5], [2.7, 3.5]], speed: 0.2, mode: back-and-forth}  # MO2
  - {type: circle, radius: 0.2, path: [[3.9, 3.4], [3.9, 0.6]], speed: 0.12, mode: back-and-forth}   # MO3
  - {type: circle, radius: 0.15, path: [[4.6, 1.2], [5.2, 2.8], [4.6, 3.0]], speed: 0.15, mode: loop}   # MO4
robot: {axle_length: 0.2, wheel_radius: 0.03, body_radius: 0.1, max_wheel_speed: 0.4, max_wheel_accel: 2.0}
sensor: {rays: 16, fov_deg: 360, max_range: 0.8}
controller: {type: smc, v_max: 0.3}
robots:
  - name: agent
    start: {x: 0.4, y: 2.0, yaw_deg: 0}
    goal: {x: 5.6, y: 2.0}
