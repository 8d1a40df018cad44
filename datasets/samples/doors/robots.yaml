# Robots and controller of scenario 'doors', written by smbc.
controller:
  type: smc
  v_max: 0.3
  accel: 0.5
  goal_tolerance: 0.05
  k_att: 1
  k_rep: 0.2
  dtg_d_r: 0
  dtg_d_phi: 0
  oa_d_r: 0.5
  oa_d_phi: 0.5
  weight: cosine
  side_hysteresis: 0.26
  d_safe: 0.4
  stop_margin: 0.05
  gamma_max_deg: 60
  goal_mask: true
  obstacle_min_scale: 1
  turn_min_scale: 1
  turn_full_deg: 90
  d_far: 0
  nearest_obstacle: true
  nearest_fade: 0.3
  speed_governor: true
  governor_margin: 0.03
  governor_inner_margin: 0.005
  governor_latency: 0
  governor_brake_share: 0.5
  escape: true
  escape_stall_time: 15
  escape_progress: 0.2
  escape_sweep_time: 8
  escape_leave_clear: 1
  escape_return_radius: 0.25
  ttc: true
  ttc_horizon: 4
  ttc_pass_bias_deg: 9.740282517224
  ttc_hysteresis_deg: 20.0535228295788
  ttc_margin: 0
  motion_d_r: 8
  motion_d_phi: 4
  lookahead: 0.2
  max_ref_error: 0.1
sensor: {rays: 16, fov_deg: 360, max_range: 0.8}
arena: {xmin: 0, ymin: 0, xmax: 6, ymax: 4, walls: true}
vision:
  obstacles:
    classes:
      - {name: "obstacles[0].look", height: 0.15, hsv_min: [170, 102, 30], hsv_max: [10, 255, 255]}
robots:
  - name: "agent"
    goal: {x: 5.5, y: 2}
    robot: {axle_length: 0.2, wheel_radius: 0.03, body_radius: 0.1, max_wheel_speed: 0.4, max_wheel_accel: 2}
    tag: {family: "tag36h11", id: 0, size: 0.08, offset: [0, 0], yaw_deg: 0}
    look: {height: 0.08, rgb: [70, 70, 70]}
