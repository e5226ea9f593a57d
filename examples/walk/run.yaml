# plnav fuse run file: the rtklibexplorer handheld walk (consumer IMU + 4 Hz RTK, real data in
# tests/data/rtklibexplorer_gnss_imu, see its DATA.md), started 10 s into the walking part
# (the user walks at ~1.2 m/s from 12.5 s), with the RTK fixes withheld for 10 s every 30 s.
# The withheld fixes are scored against the output: the outage-bridging error, 2D and 3D, in total
# and per window (windows count from the file's first epoch, half-open; docs/fgo.md).
#   build/plnav fuse --config examples/walk/run.yaml --out out/walk.csv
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
  file: ../../tests/data/rtklibexplorer_gnss_imu/walk_0827/gnss_1730_sf.pos
  sigma_h_m: 0.05                    # the file's sdn/sde/sdu are placeholders (DATA.md)
  sigma_u_m: 0.10
  start_s: 22.5                      # 10 s into the walk: a moving start
  withhold:
    - {start_s: 50, duration_s: 10}
    - {start_s: 80, duration_s: 10}
    - {start_s: 110, duration_s: 10}
prior:
  gyro_bias_deg_h: 2000              # consumer part, unknown turn-on bias
  accel_bias_mg: 10
init:
  mode: auto                         # standstill or moving: detected from the data
solver:
  mode: batch
output:
  at: positions                      # states at every position epoch, withheld ones included
