# Where to put the pseudolites on the default plnav site (examples/parking_lot): the parking
# lot of the University of the Bundeswehr Munich, modelled area ~100 x 80 m, the real GPS sky of
# 2022-01-01 from 17:30 to 19:30 GPST (the drive of the default example is at 18:28). LS as the
# paper's: the 4 highest GPS satellites above 15 deg. Keys, units, defaults: docs/plan.md.
site:
  origin_llh_deg_m: [48.0800, 11.6380, 603.0]   # the default example's start (IMU centre)
  nav_file: ../parking_lot/brdc0010.22n
  base_enu_m: [-60.0, 85.0, 12.0]               # the base on the roof NW of the lot (marker)

area:                                           # the lot the drive covers, 4 m grid
  grid: {east_m: [-40, 60], north_m: [-50, 30], spacing_m: 4, antenna_height_m: 0.0}

time:
  start: "2022-01-01 17:30:00"
  duration_s: 7200
  step_s: 300                                   # 25 epochs

signals:
  max_gps: 4
  elevation_mask_deg: 15
  pl_sigma_m: 1.8                               # the example's PL sigma

candidates:
  k: 2
  min_distance_m: 8                             # near-far: keep 8 m from every point of the lot
  max_distance_m: 250                           # signal budget of a low-power PL
  sites:                                        # the default example's two PLs, as candidates
    - {id: pole_west, position_enu_m: [-66.0, -24.0, 3.0]}    # PL01 of the default
    - {id: roof_south, position_enu_m: [15.0, -42.0, 30.0]}   # PL02 of the default
    - {id: lamp_east, position_enu_m: [75.0, -10.0, 8.0]}
    - {id: lamp_north, position_enu_m: [10.0, 45.0, 8.0]}
    - {id: gate_sw, position_enu_m: [-50.0, -62.0, 4.0]}
  segments:                                     # the base building's roof edge, 10 m above it
    - {id: base_roof, from_enu_m: [-75.0, 75.0, 22.0], to_enu_m: [-45.0, 95.0, 22.0],
       spacing_m: 10}
  polygons:                                     # the roof of the 30 m building south of the lot
    - {id: south_roof, vertices_en_m: [[-10, -75], [40, -75], [40, -60], [-10, -60]],
       up_m: 30.0, spacing_m: 10}

objective: {metric: pdop, statistic: mean, unsolvable_value: 100}
optimiser: {method: auto, exhaustive_max_combinations: 5000}
