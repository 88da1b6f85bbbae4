# Experiment 3 of the paper: point stabilisation from the origin to (1.5, 1.5, 0)
# past an obstacle on the straight line, under the nominal channel. Every key is documented in
# README.md, "Scenario keys".
name: point_stabilization
seed: 1
duration_s: 20
ts_ms: 10

reference:
  type: point
  goal: {x: 1.5, y: 1.5, theta_deg: 0}

initial_pose: {x: 0, y: 0, theta_deg: 0}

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
    - {x: 0.5, y: 0.5, radius_m: 0.15}   # diameter 0.3 m, on the start-goal line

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
    # Parking, unlike tracking, must remove centimetre offsets that only a
    # small turn-drive-turn manoeuvre can fix: stiffer position weights and
    # lighter input weights make that manoeuvre worth its cost (README, MPC).
    state_weights: [100, 100, 0.05]
    terminal_weights: [500, 500, 5]
    input_weights: [0.05, 0.005]
    input_rate_weights: [0.05, 0.005]
    # The parking alignment (park_align_*) was tuned on multiple shooting's
    # iterates (held-out seeds 21-380). Condensed, untuned, parks as well
    # (seeds 1-60: 0.25 cm median, 0.60 worst; within 5 cm by 2.92 s median,
    # 3.46 worst), but one of seeds 1-20 (8) starts an alignment in the last
    # 2 s and ends 21.8 deg off at rest (the late alignment of docs/design.md,
    # seen before on held-out seeds only). Until the alignment is tuned
    # again on condensed iterates this run keeps the formulation it was
    # tuned on; it plans no route and no path guide, so its grid is the
    # coarse one either way (docs/results.md, "Condensed solve").
    formulation: multiple_shooting
