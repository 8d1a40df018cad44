# The trap where the summed potential field stalls: a U-shaped cup open toward S with T
# straight behind its bottom. On the axis of symmetry attraction and repulsion are collinear
# and balance; the paper's controller circumnavigates the cup instead.
name: trap
description: "U-trap: the summed potential field balances on the axis of symmetry"
dt: 0.02
duration: 90
seed: 1
arena: {xmin: 0, ymin: 0, xmax: 6, ymax: 4}
obstacles:
  - {type: box, x: 3.0, y: 2.0, size_x: 0.1, size_y: 1.6}      # the cup's bottom
  - {type: box, x: 2.45, y: 2.75, size_x: 1.0, size_y: 0.1}    # upper arm
  - {type: box, x: 2.45, y: 1.25, size_x: 1.0, size_y: 0.1}    # lower arm
robot: {axle_length: 0.2, wheel_radius: 0.03, body_radius: 0.1, max_wheel_speed: 0.4, max_wheel_accel: 2.0}
sensor: {rays: 16, fov_deg: 360, max_range: 0.8}
controller: {type: smc, v_max: 0.3}
robots:
  - name: agent
    start: {x: 0.6, y: 2.0, yaw_deg: 0}
    goal: {x: 4.5, y: 2.0}
