# plnav fuse run file: the rtklibexplorer handheld walk (real data in
# tests/data/rtklibexplorer_gnss_imu, see its DATA.md), loosely coupled with plnav's own SPP of
# the rover RINEX (no base, no RTK): "LC-SPP", the baseline of the undifferenced tight coupling
# (examples/walk/tc_ud.yaml). All epochs, auto initialisation; scored against the RTK reference
# with plnav evaluate (examples/walk/README.md has the commands and the figures).
#   build/plnav ls --rover tests/data/rtklibexplorer_gnss_imu/walk_0827/gnss_1730.obs \
#     --nav tests/data/rtklibexplorer_gnss_imu/walk_0827/gnss_1730.nav \
#     --iono-coeffs 1.118e-08,-7.451e-09,-5.961e-08,1.192e-07,1.167e+05,-2.294e+05,-1.311e+05,1.049e+06 \
#     --out out/walk_spp.csv
#   build/plnav fuse --config examples/walk/lc_spp.yaml --out out/walk_lc_spp.csv
imu:
  file: ../../tests/data/rtklibexplorer_gnss_imu/walk_0827/imu_1730_sf.csv
  format: rtklibexplorer_sf          # 11 columns, Unix-style GPST, accel in g, gyro in rad/s
  mounting_rpy_deg: [180, 0, -90]    # sensor x left, y back, z up (DATA.md)
noise:                               # DATA.md densities, white terms doubled (low-pass filtered)
  gyro_arw_deg_sqrt_h: 0.456
  accel_vrw_m_s_sqrt_h: 0.0824
  gyro_bias_rw_deg_h_sqrt_h: 8.21
  accel_bias_rw_mg_sqrt_h: 0.42
lever_arm_frd_m: [0.0, -0.05, 0.0]  # GNSS antenna offset - IMU offset (DATA.md)
positions:
  file: ../../out/walk_spp.csv       # plnav ls SPP CSV (the command above); sigmas: its covariance
prior:
  gyro_bias_deg_h: 2000              # consumer part, unknown turn-on bias
  accel_bias_mg: 10
init:
  mode: auto                         # the walk starts at rest: levelled from the first second
solver:
  mode: batch
  # Time-correlated SPP errors: the u-blox class's code correlation time (docs/ls.md "Receiver
  # classes", multipath_tau_s 15 s) at the 4 Hz epoch interval, as plnav run does by default.
  position_whitening: {tau_s: 15, interval_s: 0.25}
output:
  at: positions                      # states at every position epoch
