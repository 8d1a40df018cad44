# Fig. 7: motion in a relatively narrow passage (0.6 m wide, 2 m long; the robot is 0.2 m wide).
name: passage
description: "Paper Fig. 7: a narrow passage"
dt: 0.02
duration: 90
seed: 1
arena: {xmin: 0, ymin: 0, xmax: 6, ymax: 4}
obstacles:
  # walls that funnel into the passage between y = 1.7 and y = 2.3, x = 2 .. 4
  - {type: box, x: 3.0, y: 1.55, size_x: 2.0, size_y: 0.3}
  - {type: box, x: 3.0, y: 2.45, size_x: 2.0, size_y: 0.3}
  - {type: box, x: 2.0, y: 0.7, size_x: 0.1, size_y: 1.4}
  - {type: box, x: 2.0, y: 3.3, size_x: 0.1, size_y: 1.4}
robot: {axle_length: 0.2, wheel_radius: 0.03, body_radius: 0.1, max_wheel_speed: 0.4, max_wheel_accel: 2.0}
sensor: {rays: 16, fov_deg: 360, max_range: 0.8}
controller: {type: smc, v_max: 0.3}
robots:
  - name: agent
    start: {x: 0.5, y: 1.2, yaw_deg: 0}
    goal: {x: 5.5, y: 2.8}
