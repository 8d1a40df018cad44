# Fig. 4: stationary obstacles between S and T; one agent.
name: stationary
description: "Paper Fig. 4: smooth navigation through stationary obstacles"
dt: 0.02
duration: 60
seed: 1
arena: {xmin: 0, ymin: 0, xmax: 5, ymax: 4}
obstacles:
  - {type: circle, x: 1.6, y: 2.05, radius: 0.3}
  - {type: box, x: 2.8, y: 1.3, size_x: 0.5, size_y: 0.9, yaw_deg: 20}
  - {type: circle, x: 3.3, y: 2.9, radius: 0.25}
  - {type: polygon, points: [[3.7, 1.9], [4.1, 2.1], [3.9, 2.5]]}
robot: {axle_length: 0.2, wheel_radius: 0.03, body_radius: 0.1, max_wheel_speed: 0.4, max_wheel_accel: 2.0}
sensor: {rays: 16, fov_deg: 360, max_range: 0.8}
controller: {type: smc, v_max: 0.3}
robots:
  - name: agent
    start: {x: 0.4, y: 2.0, yaw_deg: 0}
    goal: {x: 4.6, y: 2.0}
