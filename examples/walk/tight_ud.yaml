# plnav fuse run file: the rtklibexplorer handheld walk, tightly coupled with the rover alone
# (undifferenced pseudoranges and Doppler, no base): the u-blox F9P's raw GNSS (gnss_1730.obs /
# gnss_1730.nav, convbin of gnss_1730.ubx; tests/data/rtklibexplorer_gnss_imu/DATA.md) and the
# consumer IMU of run.yaml. The nav file has only 4 GPS ephemerides (G10 G23 G27 G32) and no ION
# ALPHA/BETA: RTKLIB's default Klobuchar set (rtkcmn.c) as gnss.iono_coeffs.
#   build/plnav fuse --config examples/walk/tight_ud.yaml --out out/walk_tight_ud.csv
#   build/plnav evaluate --truth tests/data/rtklibexplorer_gnss_imu/walk_0827/gnss_1730_sf.pos \
#       --est out/walk_tight_ud.csv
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
gnss:                                # no base: undifferenced (docs/fgo.md "Tight coupling")
  rover: ../../tests/data/rtklibexplorer_gnss_imu/walk_0827/gnss_1730.obs
  nav: ../../tests/data/rtklibexplorer_gnss_imu/walk_0827/gnss_1730.nav
  iono_coeffs: [1.118e-08, -7.451e-09, -5.961e-08, 1.192e-07, 116700, -229400, -131100, 1049000]
prior:
  gyro_bias_deg_h: 2000              # consumer part, unknown turn-on bias
  accel_bias_mg: 10
init:
  mode: auto
solver:
  mode: batch
