# plnav fuse run file (docs/fgo.md), tightly coupled: the gnss and tight sections with every key.
imu:
  file: imu.csv
  format: plnav_csv
coupling: tight
gnss:
  rover: rover.obs
  base: base.obs
  nav: [brdc0010.22n]
  pl_config: pl.yaml
  base_llh_deg_m: [48.0795, 11.6372, 545.0]
  code: C1C
  max_gps: 4
  elevation_mask_deg: 10
  pls: [PL01, PL02]
  sat_sigma_a_m: 0.3
  sat_sigma_b_m: 0.3
  pl_sigma_m: 0.5
tight:
  clock_white_frequency_m_sqrt_s: 0.1
  clock_random_walk_frequency_m_s_sqrt_s: 0.01
  prior_clock_m: 1000
  prior_clock_drift_m_s: 10
  estimate_pl_bias: true
  pl_bias_rw_m_sqrt_s: 0.01
  prior_pl_bias_m: 10
  robust_loss: cauchy
  loss_scale: 3
  doppler: true
  doppler_sigma_m_s: 0.1
  pseudorange_sigma_scale: 1
init:
  mode: reference
  reference_file: truth.csv
solver:
  mode: fixed-lag
  window_nodes: 10
  window_iterations: 4
  position_whitening: {tau_s: 5, interval_s: 1}
output:
  at: positions
  fixed_lag: both
