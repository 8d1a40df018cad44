# doors.yaml as smbc synth ran it; its file names are relative to this folder
name: doors
description: "Paper Fig. 5: stationary obstacles and door openings"
dt: 0.02
duration: 90
seed: 1
arena: {xmin: 0, ymin: 0, xmax: 6, ymax: 4}
obstacles:
  - {type: box, x: 2.0, y: 1.3, size_x: 0.1, size_y: 2.6}
  - {type: box, x: 2.0, y: 3.65, size_x: 0.1, size_y: 0.7}
  - {type: box, x: 4.0, y: 0.35, size_x: 0.1, size_y: 0.7}
  - {type: box, x: 4.0, y: 2.7, size_x: 0.1, size_y: 2.6}
  - {type: circle, x: 1.0, y: 1.2, radius: 0.25}
  - {type: circle, x: 3.0, y: 2.0, radius: 0.25}
  - {type: box, x: 5.0, y: 2.6, size_x: 0.4, size_y: 0.4, yaw_deg: 30}
robot: {axle_length: 0.2, wheel_radius: 0.03, body_radius: 0.1, max_wheel_speed: 0.4, max_wheel_accel: 2.0}
sensor: {rays: 16, fov_deg: 360, max_range: 0.8}
controller: {type: smc, v_max: 0.3}
camera: {height: 3.0, tilt_deg: 0, hfov_deg: 100, width: 1280, height_px: 720, distortion: [-0.08, 0.01, 0, 0, 0]}
render: {noise_std: 2.0, light_gradient: 0.15, vignetting: 0.2}
floor_tags: ../../calibration/floor.yaml
robots:
  - name: agent
    start: {x: 0.5, y: 2.0, yaw_deg: 0}
    goal: {x: 5.5, y: 2.0}
