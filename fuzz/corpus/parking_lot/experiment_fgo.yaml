# Experiment with every documented key (docs/run.md): the fgo section carries the fgo module's
# option sections (noise, lever arm, prior, solver, tight), ls and outputs all keys. Paths are
# relative to this file; the fuzz target reads it without checking that input files exist.
name: parking_lot_fgo
seed: 3
scenario: scenario.yaml
inputs:
  rover_obs: rover.obs
  base_obs: base.obs
  nav: [brdc0010.22n]
  pl_config: pl.yaml
  imu: imu.csv
  truth: truth.csv
base:
  llh_deg_m: [48.0795, 11.6372, 545.0]
ls:
  max_gps: 4
  elevation_mask_deg: 10
  code: C1C
  systems: G
  sat_sigma_a_m: 0.3
  sat_sigma_b_m: 0.3
  pl_sigma_m: 0.5
  chi2: flag
  chi2_false_alarm: 0.001
  estimate_pl_bias: false
  smoothing_epochs: 0
fgo:
  init: auto
  tc: true
  noise: {gyro_arw_deg_sqrt_h: 0.3, accel_vrw_m_s_sqrt_h: 0.1, gyro_bias_rw_deg_h_sqrt_h: 10, accel_bias_rw_mg_sqrt_h: 0.1}
  lever_arm_frd_m: [0, 0, -0.1249]
  prior: {position_m: 1.0, velocity_m_s: 0.5, roll_pitch_deg: 2, yaw_deg: 10, gyro_bias_deg_h: 50, accel_bias_mg: 5}
  solver:
    robust_loss: huber
    loss_scale: 3
    position_cov_scale: 8
    max_node_interval_s: 1.0
    max_imu_gap_s: 0.05
    max_imu_gap_error_s: 5.0
    earth_rotation: true
    max_iterations: 30
    compute_covariance: false
    gate_sigma: 10
    gate_accel_sigma_m_s2: 5
  tight:
    clock_white_frequency_m_sqrt_s: 0.1
    clock_random_walk_frequency_m_s_sqrt_s: 0.01
    prior_clock_m: 1000
    prior_clock_drift_m_s: 10
    estimate_pl_bias: false
    pl_bias_rw_m_sqrt_s: 0.01
    prior_pl_bias_m: 10
    robust_loss: huber
    loss_scale: 3
    doppler: true
    doppler_sigma_m_s: 0.1
    pseudorange_sigma_scale: 1
evaluation:
  start_s: 30
  duration_s: 80
  reference: antenna
  plot_window_s: 30
configurations:
  - {name: GPS, pls: []}
  - {name: GPS+2PL, pls: [PL01, PL02]}
outputs:
  dir: out
  plots: false
  kml: false
  trajectories: true
