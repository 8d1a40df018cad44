# Fig. 6: a cluster of obstacles "where many mobile robot controllers get stuck": a
# concave arrangement of boxes and discs across the straight line from S to T.
name: cluster
description: "Paper Fig. 6: a concave cluster of stationary obstacles"
dt: 0.02
duration: 90
seed: 1
arena: {xmin: 0, ymin: 0, xmax: 6, ymax: 4}
obstacles:
  - {type: box, x: 3.0, y: 2.0, size_x: 0.3, size_y: 1.2}
  - {type: box, x: 2.6, y: 2.75, size_x: 0.9, size_y: 0.25, yaw_deg: -25}
  - {type: box, x: 2.6, y: 1.25, size_x: 0.9, size_y: 0.25, yaw_deg: 25}
  - {type: circle, x: 3.6, y: 2.8, radius: 0.2}
  - {type: circle, x: 3.7, y: 1.3, radius: 0.2}
  - {type: circle, x: 1.5, y: 3.2, radius: 0.2}
  - {type: circle, x: 4.6, y: 2.3, radius: 0.2}
robot: {axle_length: 0.2, wheel_radius: 0.03, body_radius: 0.1, max_wheel_speed: 0.4, max_wheel_accel: 2.0}
sensor: {rays: 16, fov_deg: 360, max_range: 0.8}
controller: {type: smc, v_max: 0.3}
robots:
  - name: agent
    start: {x: 0.5, y: 2.0, yaw_deg: 0}
    goal: {x: 5.5, y: 2.0}
