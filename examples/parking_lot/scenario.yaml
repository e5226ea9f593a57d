# The default plnav scenario, modelled on the paper's experiment: a low-speed drive on the
# parking lot of the University of the Bundeswehr Munich (Neubiberg), a static base on a
# nearby roof, two pseudolites, a MEMS IMU 0.1249 m below the GNSS antenna, and the real GPS
# sky of 2022-01-01 18:28 GPST from the IGS broadcast ephemeris. Every value and why: README.md.
# Keys, units and defaults: docs/simulate.md.
name: parking_lot
nav_file: brdc0010.22n
start_time: "2022-01-01 18:28:00"   # GPS time; settling starts here, the drive at 18:28:30
settling_s: 30
duration_s: 80
origin_llh_deg_m: [48.0800, 11.6380, 603.0]   # ~556 m above sea level + ~47 m geoid
gnss_rate_hz: 1
imu_rate_hz: 200
elevation_mask_deg: 10
max_gps: 4
seed: 1
lever_arm_frd_m: [0.0, 0.0, -0.1249]   # antenna 0.1249 m above the IMU centre

trajectory:                            # ~220 m at walking-to-cycling speed, three turns
  heading_deg: 90                      # start heading east
  segments:
    - speed_change: {speed_m_s: 3.0, duration_s: 6}
    - cruise: {duration_s: 12}
    - turn: {turn_deg: 90, radius_m: 8}     # right, to the south
    - cruise: {duration_s: 8}
    - turn: {turn_deg: 90, radius_m: 8}     # right, to the west
    - cruise: {duration_s: 14}
    - turn: {turn_deg: -90, radius_m: 8}    # left, to the south
    - cruise: {duration_s: 6}
    - speed_change: {speed_m_s: 0.0, duration_s: 6}

base:
  position_enu_m: [-60.0, 85.0, 12.0]  # roof of a building ~105 m NW of the start

pseudolites:
  - id: PL01                           # pole at the west side of the lot, 3 m above the start
    sat: E51
    position_enu_m: [-66.0, -24.0, 3.0]
    clock: {bias_m: 1.5, drift_m_s: 0.01, bias_rw_m_sqrt_s: 0.02}
  - id: PL02                           # roof edge of a 30 m building south of the lot
    sat: E52
    position_enu_m: [15.0, -42.0, 30.0]
    clock: {bias_m: -2.0, drift_m_s: -0.01, bias_rw_m_sqrt_s: 0.02}

errors:
  cn0: {sat_zenith_dbhz: 48, sat_horizon_dbhz: 36, pl_at_ref_dbhz: 50, pl_ref_distance_m: 50,
        pl_min_dbhz: 32, pl_max_dbhz: 55}
  # Both receivers are u-blox F9P-class (receiver class `ublox`, docs/simulate.md "Receiver
  # classes"): C/N0-dependent code and FLL Doppler noise, a multipath range rate that grows with
  # the antenna speed, a TCXO clock (Brown & Hwang h0/h-2) that starts anywhere in +-0.5 ms with
  # a drift of a fraction of a ppm, drawn from the seed, and 1 ms clock jumps at |dt| > 0.5 ms.
  # The multipath below is the environment (README.md: why these levels).
  rover:                               # moving car among parked cars and buildings
    receiver_class: ublox
    satellite_multipath: {sigma_m: 1.0, tau_s: 5}
    pseudolite_multipath: {sigma_m: 1.5, tau_s: 10}
  base:                                # static antenna: slower and smaller multipath
    receiver_class: ublox
    satellite_multipath: {sigma_m: 0.4, tau_s: 60}
    pseudolite_multipath: {sigma_m: 0.8, tau_s: 120}

imu:
  # BMI088 / MTi-1 class MEMS (docs/imu.md). The preset gives the white noise, the turn-on biases
  # and the bias random walk: the densities the estimator uses (plnav run's fgo noise). On top,
  # the errors a real part has and the estimator does NOT model (issue 9 item 3), from data sheets:
  #  - scale factor: BMI088 data sheet (BST-BMI088-DS001) gyro sensitivity tolerance +-1 %, taken
  #    as a 3-sigma bound -> 0.3 % (3000 ppm) 1 sigma; the same 0.3 % for the accelerometer;
  #  - misalignment: BMI088 cross-axis sensitivity +-1 % (10 mrad) as a 3-sigma bound -> 3 mrad
  #    1 sigma per off-diagonal element, gyro and accel;
  #  - bias instability: Xsens MTi-1 data sheet "in-run bias stability" 10 deg/h (gyro) and
  #    0.03 mg = 30 ug (accel), as first-order Gauss-Markov with tau = 100 s (the Allan
  #    minimum of such parts lies at 10-1000 s; 100 s is the preset's convention, docs/imu.md).
  preset: automotive
  gyro_scale_factor_ppm: 3000
  accel_scale_factor_ppm: 3000
  gyro_misalignment_mrad: 3
  accel_misalignment_mrad: 3
  gyro_bias_instability_deg_h: 10
  accel_bias_instability_ug: 30
  bias_instability_tau_s: 100
