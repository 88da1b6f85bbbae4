# Experiment 2 of the paper: eight-curve reference tracking with four static and
# four moving obstacles, under the nominal channel. Every key is documented in
# README.md, "Scenario keys".
name: eight
seed: 1
duration_s: 50
ts_ms: 10

reference:
  type: eight           # x = 5 sin(phi), y = 5 sin(phi) cos(phi), phi = 2 pi t / period_s
  radius_m: 5
  period_s: 50          # T_sim

initial_pose: {x: 0, y: 0, theta_deg: 45}   # on the reference at slot 0

robot:
  radius_m: 0.34
  safety_radius_m: 0.54
  max_speed_mps: 1.0
  max_yaw_rate_dps: 140
  command_timeout_ms: 100   # the base drives on with its last input this long when none comes, then stops

noise:
  input_speed_std_mps: 0.005
  input_yaw_rate_std_radps: 0.0349
  range_std_m: 0.1
  bearing_std_rad: 0.0349

obstacles:
  static:
    - {x: 2.7,  y: 1.7, radius_m: 0.5}
    - {x: 5.0,  y: 0.0, radius_m: 0.1}
    - {x: -1.9, y: 1.4, radius_m: 0.3}
    - {x: -5.0, y: 0.0, radius_m: 0.15}
  moving:
    - {x: 0.5,  y: 2.5, heading_deg: 180,  speed_mps: 0.25, radius_m: 0.25}
    - {x: 4.0,  y: 0.0, heading_deg: 90,   speed_mps: 0.5,  radius_m: 0.15}
    - {x: -1.5, y: 6.0, heading_deg: -90,  speed_mps: 0.2,  radius_m: 0.1}
    - {x: 6.5,  y: 3.0, heading_deg: -180, speed_mps: 0.5,  radius_m: 0.15}

channel:
  sensor_to_controller:   {snr_db: 15, max_delay_ms: 50, block_length: 100, code_rate: 1, loss_model: paper}
  controller_to_actuator: {snr_db: 20, max_delay_ms: 10, block_length: 100, code_rate: 1, loss_model: paper}

controller:
  algorithm: mpc
  compensation: paper
  ekf:
    # Not in the paper: readings whose innovation lies outside the 99.9 %
    # chi-square gate are not fused (docs/design.md, EKF).
    outlier_gate_probability: 0.999
  mpc:
    horizon_slots: 100
    interval_slots: [5, 5, 10, 20, 20, 20, 20]   # move blocking: fine near, coarse far
    # While the path guide is on, the intervals are 5 slots for 0.2 s, then
    # 10 (the last repeated to the horizon), so that the MPC can follow the
    # guide's turns (docs/configuration.md).
    path: {interval_slots: [5, 5, 5, 5, 10]}
