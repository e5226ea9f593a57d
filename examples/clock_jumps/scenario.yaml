# The parking_garage drive with u-blox-class receivers whose clocks are started so that each
# makes one 1 ms clock jump at a known time: the rover in the open lot (drive time ~15 s), the
# base while the rover is in the canyon (drive time ~60 s). Code and phase of every signal of
# that receiver jump by 299792.458 m, its Doppler does not (docs/simulate.md "Receiver
# classes"). For the estimator's jump detection and repair (issue 18). README.md: the numbers.
name: clock_jumps
nav_file: ../parking_lot/brdc0010.22n
start_time: "2022-01-01 18:28:00"   # GPS time; settling starts here, the drive at 18:28:30
settling_s: 30
duration_s: 150
origin_llh_deg_m: [48.0800, 11.6380, 603.0]
gnss_rate_hz: 1
imu_rate_hz: 200
elevation_mask_deg: 10
max_gps: 4
seed: 1
lever_arm_frd_m: [0.0, 0.0, -0.1249]

trajectory:                            # ~350 m; drive times in the comments (s)
  heading_deg: 90                      # start heading east on the open lot
  segments:
    - speed_change: {speed_m_s: 3.0, duration_s: 6}     # 0 .. 6
    - cruise: {duration_s: 10}                          # .. 16
    - turn: {turn_deg: -90, radius_m: 8}                # .. 20.2, left, to the north
    - cruise: {duration_s: 9.8}                         # .. 30: enters the canyon at ENU (48, 36)
    - speed_change: {speed_m_s: 2.0, duration_s: 4}     # .. 34
    - cruise: {duration_s: 41}                          # .. 75, north through the canyon
    - turn: {turn_deg: 90, radius_m: 6}                 # .. 79.7, right, onto the ramp (east)
    - cruise: {duration_s: 15.3}                        # .. 95, under the upper deck
    - speed_change: {speed_m_s: 3.0, duration_s: 4}     # .. 99, out into the open
    - cruise: {duration_s: 12}                          # .. 111
    - turn: {turn_deg: 90, radius_m: 8}                 # .. 115.2, right, to the south
    - cruise: {duration_s: 20}                          # .. 135.2
    - speed_change: {speed_m_s: 0.0, duration_s: 6}     # .. 141.2, then standing to 150

# The rover's sky, drive times (s). Elevations in deg, azimuth from north through east. Sky at
# this hour (README.md): G29 88 deg near zenith, G25 62/101, G31 54/281, G02 29/48, G12 26/103,
# G26 23/294, G18 20/181, G20 14/75.
rover_sky_mask:
  - start_s: 30                        # canyon, south half: car park east, office block west
    duration_s: 20                     # -> G29, G25, G31
    sectors:
      - {az_from_deg: 20, az_to_deg: 160, elevation_deg: 55}    # car park, east
      - {az_from_deg: 160, az_to_deg: 200, elevation_deg: 35}   # canyon axis, south
      - {az_from_deg: 200, az_to_deg: 340, elevation_deg: 50}   # office block, west
      - {az_from_deg: 340, az_to_deg: 20, elevation_deg: 30}    # canyon axis, north
  - start_s: 50                        # canyon, north half: the car park's high main block
    duration_s: 25                     # east, its low north wing NE -> G29, G31, G02
    sectors:
      - {az_from_deg: 30, az_to_deg: 70, elevation_deg: 25}     # over its low north wing
      - {az_from_deg: 70, az_to_deg: 200, elevation_deg: 65}    # car park's main block
      - {az_from_deg: 200, az_to_deg: 30, elevation_deg: 50}    # office block, west and north
  - start_s: 75                        # ramp under the cantilevered upper deck
    duration_s: 20                     # -> G29, G25; PL02 blocked as well: 3 signals in all
    sectors:
      - {az_from_deg: 0, az_to_deg: 360, elevation_deg: 50}     # deck edge all around
      - {az_from_deg: 200, az_to_deg: 340, elevation_deg: 60}   # deck overhang, west

base:
  position_enu_m: [-60.0, 85.0, 12.0]  # the parking_lot base: roof ~105 m NW of the start

pseudolites:
  - id: PL01                           # wall across the ramp, at the canyon's north end
    sat: E51
    position_enu_m: [50.0, 146.0, 5.0]
    clock: {bias_m: 1.5, drift_m_s: 0.01, bias_rw_m_sqrt_s: 0.02}
  - id: PL02                           # lamp pole at the canyon's south entrance
    sat: E52
    position_enu_m: [38.0, 30.0, 6.0]
    clock: {bias_m: -2.0, drift_m_s: -0.01, bias_rw_m_sqrt_s: 0.02}
    rover_blocked:                     # the car park is in between while on the ramp
      - {start_s: 75, duration_s: 20}

errors:                                # as examples/parking_lot (README.md there: why)
  cn0: {sat_zenith_dbhz: 48, sat_horizon_dbhz: 36, pl_at_ref_dbhz: 50, pl_ref_distance_m: 50,
        pl_min_dbhz: 32, pl_max_dbhz: 55}
  rover:
    receiver_class: ublox
    # thr = 0.5 ms * c = 149896.229 m; b = 147671.2 + 50 t crosses thr at t = 44.5 s of the
    # recording (drive time 14.5 s): the jump lands at epoch 45 (+-2: the TCXO's random walk
    # moves b by 33 m (1 sigma) over 45 s, 0.7 s at 50 m/s).
    clock: {bias_m: 147671.2, drift_m_s: 50.0}
    satellite_multipath: {sigma_m: 1.0, tau_s: 5}
    pseudolite_multipath: {sigma_m: 1.5, tau_s: 10}
  base:
    receiver_class: ublox
    # b = -139156.2 - 120 t crosses -thr at t = 89.5 s (drive time 59.5 s, the canyon's north
    # half): epoch 90 (+-2: 93 m of random walk over 90 s, 0.8 s at 120 m/s), a step of
    # +299792.458 m.
    clock: {bias_m: -139156.2, drift_m_s: -120.0}
    satellite_multipath: {sigma_m: 0.4, tau_s: 60}
    pseudolite_multipath: {sigma_m: 0.8, tau_s: 120}

imu:
  preset: automotive
