# Fig. 9: a spirally shaped room; the goal is its inner point. Walls 0.1 m thick, corridors
# about 0.8 m wide, winding one and a half turns inward.
name: spiral
description: "Paper Fig. 9: the inner point of a spiral room"
dt: 0.02
duration: 180
seed: 1
arena: {xmin: 0, ymin: 0, xmax: 5, ymax: 5}
obstacles:
  # outer ring, open at the bottom-left: entry at x = 0.5 .. 1.3 on the bottom wall y = 0.5
  - {type: box, x: 3.0, y: 0.5, size_x: 3.4, size_y: 0.1}     # bottom, from x = 1.3 to 4.7
  - {type: box, x: 4.7, y: 2.6, size_x: 0.1, size_y: 4.2}     # right, y = 0.5 .. 4.7
  - {type: box, x: 2.6, y: 4.7, size_x: 4.2, size_y: 0.1}     # top, x = 0.5 .. 4.7
  - {type: box, x: 0.5, y: 2.6, size_x: 0.1, size_y: 4.2}     # left, y = 0.5 .. 4.7
  # inner ring, x = 1.3 .. 3.9, y = 1.3 .. 3.9, open on its right side at y = 1.3 .. 2.1
  - {type: box, x: 2.6, y: 1.3, size_x: 2.7, size_y: 0.1}
  - {type: box, x: 1.3, y: 2.6, size_x: 0.1, size_y: 2.7}
  - {type: box, x: 2.6, y: 3.9, size_x: 2.7, size_y: 0.1}
  - {type: box, x: 3.9, y: 3.0, size_x: 0.1, size_y: 1.8}
robot: {axle_length: 0.2, wheel_radius: 0.03, body_radius: 0.1, max_wheel_speed: 0.4, max_wheel_accel: 2.0}
sensor: {rays: 16, fov_deg: 360, max_range: 0.8}
controller: {type: smc, v_max: 0.3}
robots:
  - name: agent
    start: {x: 0.9, y: 0.2, yaw_deg: 90}
    goal: {x: 2.6, y: 2.6}
