# plnav fuse run file: the rtklibexplorer handheld walk (real data in
# tests/data/rtklibexplorer_gnss_imu, see its DATA.md) tightly coupled with the rover's own
# pseudoranges and Doppler, without a base: "TC-UD", the undifferenced tight coupling of issue 21,
# compared with the loosely coupled SPP baseline examples/walk/lc_spp.yaml (same IMU, mounting,
# noise, lever arm, prior, initialisation). Scored against the RTK reference with plnav evaluate
# (examples/walk/README.md).
#   build/plnav fuse --config examples/walk/tc_ud.yaml --out out/walk_tc_ud.csv
# The rover has 4 GPS satellites with an ephemeris (G10 G23 G27 G32; DATA.md "Rover RINEX").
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
coupling: tight
gnss:
  receiver_class: ublox              # u-blox F9P
  rover: ../../tests/data/rtklibexplorer_gnss_imu/walk_0827/gnss_1730.obs
  nav: ../../tests/data/rtklibexplorer_gnss_imu/walk_0827/gnss_1730.nav
  # No base: undifferenced. The nav file has no Klobuchar coefficients; RTKLIB's fallback set
  # (DATA.md "Ionosphere coefficients"):
  iono_coeffs: [1.118e-08, -7.451e-09, -5.961e-08, 1.192e-07, 1.167e+05, -2.294e+05, -1.311e+05, 1.049e+06]
prior:
  gyro_bias_deg_h: 2000              # consumer part, unknown turn-on bias
  accel_bias_mg: 10
init:
  mode: auto                         # the walk starts at rest: levelled from the first second
solver:
  mode: batch
output:
  at: positions                      # every rover epoch with an LS fix (4 Hz), as LC-SPP's
