#pragma once
/// @file limits.hpp
/// Physical plausibility limits for every input quantity, stated once (docs/limits.md lists
/// them with their reasons). Readers check values against these at load time and throw
/// InputError naming the file and line (or the YAML key); nothing outside them reaches a solver
/// or a writer. The limits are deliberately wide: they reject what cannot be a measurement of a
/// vehicle or a person near the Earth's surface, not what is merely unusual.

namespace plnav::limits {

// --- Positions near the Earth's surface ---------------------------------------------------
/// Ellipsoidal height range of a receiver or transmitter (m): Dead Sea shore to a stratospheric
/// balloon. A position with |r_ecef| far from the ellipsoid is a unit or column error.
inline constexpr double kMinHeight_m = -1000.0;
inline constexpr double kMaxHeight_m = 50000.0;
/// Geodetic latitude magnitude (deg) and longitude magnitude (deg, -180..360 accepted by
/// readers that take 0..360).
inline constexpr double kMaxAbsLatitude_deg = 90.0;
inline constexpr double kMaxAbsLongitude_deg = 360.0;
/// Distance of an ECEF position from the Earth's centre (m): the WGS84 polar radius
/// (6356752.314 m) plus kMinHeight_m to the equatorial radius (6378137 m) plus kMaxHeight_m.
/// Outside, a point is not near the ground whatever its latitude: kilometres written where
/// metres belong (|r| ~ 6.4e3 m), a zero vector, a column of another quantity. The exact
/// height check (kMinHeight_m, kMaxHeight_m) follows it (yaml::read_position).
inline constexpr double kMinEcefRadius_m = 6356752.314245 + kMinHeight_m;
inline constexpr double kMaxEcefRadius_m = 6378137.0 + kMaxHeight_m;
/// Extent of one planned area about its origin (m): every site, candidate, grid and area point
/// of a PLAN.yaml lies within 20 km east/north and 5 km up or down of the origin, whose local
/// ENU tangent plane is the datum of every ENU key; a site farther off is almost always a
/// swapped lat/lon or a unit slip (lat/lon swapped near Munich lands ~4000 km away).
inline constexpr double kMaxAreaHorizontal_m = 20000.0;
inline constexpr double kMaxAreaVertical_m = 5000.0;
/// Latitude magnitude (deg) of a simulated scenario's origin: the drive is laid out in the ENU
/// plane of the origin, whose east/north axes turn by tan(lat)/R per metre of easting (meridian
/// convergence): 0.5 deg per km at 89 deg, and undefined at a pole.
inline constexpr double kMaxAbsSimOriginLatitude_deg = 89.0;
/// Ellipsoidal height (m) of the origin of a simulated scenario or a planned site: ground
/// areas (the highest ground is ~8.8 km); the simulator's troposphere, sky masks and ground
/// pseudolites model nothing above, and 1e4 km was a unit slip.
inline constexpr double kMaxSiteOriginHeight_m = 10000.0;
/// Rover antenna height (m) of a planned grid: the ENU up of the grid plane at the origin,
/// within +-1 km (a mast, a roof deck, a hillside area below or above the origin); farther is a
/// unit slip (mm or ft written as m) long before the area's 5 km vertical datum limit.
inline constexpr double kMaxPlanAntennaHeight_m = 1000.0;
/// Elevation mask range (deg) of the simulator and the planner: -5 deg lets a receiver on a
/// mast or a hill track below its horizon; above 89 deg no satellite is left to track.
inline constexpr double kMinElevationMask_deg = -5.0;
inline constexpr double kMaxElevationMask_deg = 89.0;

// --- Motion ------------------------------------------------------------------------------
/// Speed of a land vehicle, UAV or person (m/s); 1000 m/s covers any airliner.
inline constexpr double kMaxSpeed_m_s = 1000.0;
/// Angular rate one IMU sample may report (rad/s): 2000 deg/s, the largest common MEMS range,
/// with margin (MEMS gyros saturate at 250-4000 deg/s).
inline constexpr double kMaxGyro_rad_s = 100.0;
/// Specific force one IMU sample may report (m/s^2): 400 m/s^2 ~ 40 g, above every navigation
/// MEMS range (2-16 g) with margin for shocks.
inline constexpr double kMaxAccel_m_s2 = 400.0;
/// Radius of a simulated turn (m): 100 km is a gentle motorway curve many times over; a larger
/// radius at walking speed makes a turn that lasts longer than kMaxDuration_s.
inline constexpr double kMaxTurnRadius_m = 1.0e5;
/// Heading change of one simulated turn (deg): ten full circles.
inline constexpr double kMaxTurn_deg = 3600.0;
/// Distance from the first fix an initial position given in the config may be (m).
inline constexpr double kMaxInitOffset_m = 1000.0;

// --- Geometry of the rig -------------------------------------------------------------------
/// Lever-arm component (m): a rig is smaller than a large truck.
inline constexpr double kMaxLeverArm_m = 50.0;
/// Distance from a pseudolite to the working area it serves (m).
inline constexpr double kMaxPseudoliteRange_m = 100000.0;

// --- Sigmas and noise densities ----------------------------------------------------------
/// Largest position sigma a fix may state (m): beyond this it carries no information.
inline constexpr double kMaxPositionSigma_m = 10000.0;
/// Smallest position sigma (m): below 0.1 mm a fix claims more than any receiver delivers and
/// makes the normal equations singular in double precision.
inline constexpr double kMinPositionSigma_m = 1e-4;
/// Largest pseudorange sigma (m) and noise density of any IMU/clock process (SI units per
/// sqrt(s) or per sqrt(Hz)); densities must be > 0 and at most this.
inline constexpr double kMaxPseudorangeSigma_m = 10000.0;
inline constexpr double kMaxNoiseDensity = 1e3;
/// Smallest range sigma (m) any pseudorange, pseudolite or clock-bias sigma may state: 1 um,
/// a thousand times below carrier-phase noise (~1 mm); a smaller sigma claims what no
/// receiver measures, and 1e-300 made the weights 1/sigma^2 overflow to inf inside Ceres.
inline constexpr double kMinRangeSigma_m = 1e-6;
/// Code sigma (m) of a planned pseudolite (PLAN.yaml signals.pl_sigma_m, a site's sigma_m): at
/// least 1 mm, the carrier-phase level that no code measurement reaches; a smaller one makes one
/// pseudolite row outweigh every satellite row (0.3 m) by more than 1e5 in sigma3d_m.
inline constexpr double kMinPlanPseudoliteSigma_m = 1e-3;
/// Largest sigma (m) of any planned signal (PLAN.yaml signals.sat_sigma_a_m, sat_sigma_b_m,
/// pl_sigma_m, a site's sigma_m): 1 km, where a row weighs 1e-6 of a 1 m row and adds nothing
/// to the planned LS; a larger one is a unit slip.
inline constexpr double kMaxPlanSigma_m = 1e3;
/// Smallest velocity / range-rate sigma (m/s): 1 um/s, a thousand times below the Doppler
/// noise of a geodetic receiver (~1 mm/s).
inline constexpr double kMinVelocitySigma_m_s = 1e-6;
/// Smallest noise density of any IMU/clock process (SI units per sqrt(s) or per sqrt(Hz)):
/// 1e-15, below the smallest figure of any sensor (a strategic-grade gyro's bias random walk
/// ~1e-12 rad/s^2/sqrt(Hz); an H-maser's frequency random walk ~1e-9 m/s/sqrt(s)), yet its
/// square times a 1 ms step (1e-33) stays far from double underflow.
inline constexpr double kMinNoiseDensity = 1e-15;
/// Smallest attitude sigma (deg): 1e-6 deg (3.6 mas), far below any attitude source (~1e-3 deg).
inline constexpr double kMinAngleSigma_deg = 1e-6;
/// Smallest gyro bias sigma, bias instability or resolution (LSB) an IMU error model may state
/// besides 0 (= none), rad/s: 1e-12 rad/s (2e-7 deg/h), below the bias stability of any gyro
/// (strategic grade ~1e-4 deg/h); a 1e-310 rad/s LSB made every simulated sample inf.
inline constexpr double kMinGyroSigma_rad_s = 1e-12;
/// The same for the accelerometer (m/s^2): 1e-9 m/s^2 (0.1 ng), below the bias stability of any
/// navigation accelerometer (~1 ug = 1e-5 m/s^2).
inline constexpr double kMinAccelSigma_m_s2 = 1e-9;
/// Smallest Allan-variance coefficient h0 (s) or h-2 (1/s) of a simulated receiver clock
/// besides 0 (= off): 1e-46, twenty orders below a TCXO's (h0 2e-19 s, h-2 2e-20 /s) and far
/// below an OCXO's (2e-25, 6e-25); the random-walk densities it gives (c sqrt(h0/2) = 2e-15
/// m/sqrt(s), c pi sqrt(2 h-2) = 1.3e-14 m/s/sqrt(s)) stay above kMinNoiseDensity.
inline constexpr double kMinAllanCoefficient = 1e-46;
/// Smallest tracking-loop (FLL/PLL) noise bandwidth (Hz) a simulated receiver may state: 1 mHz,
/// a loop that needs ~1000 s to settle; receivers use 0.5-10 Hz. The FLL Doppler sigma grows
/// with sqrt(bandwidth): 1e-300 Hz gave a sigma of 1e-150 Hz, far below kMinDopplerSigma_Hz.
inline constexpr double kMinLoopBandwidth_Hz = 1e-3;
/// Largest tracking-loop bandwidth (Hz): 1 kHz, a hundred times the widest receiver loop
/// (~10 Hz); beyond, the loop tracks noise, not a signal.
inline constexpr double kMaxLoopBandwidth_Hz = 1e3;
/// Coherent integration time of a simulated tracking loop (s): 0.1 ms (a tenth of a GPS C/A
/// code period) to 1 s (far beyond the 20 ms data-bit limit of a data channel).
inline constexpr double kMinLoopIntegration_s = 1e-4;
inline constexpr double kMaxLoopIntegration_s = 1.0;
/// Smallest multipath decorrelation distance (m) of a simulated antenna: 1 mm, 1/190 of the GPS
/// L1 wavelength over which a multipath pattern decorrelates; the correlation time is this
/// distance over the speed, and 1e-300 m made it ~1e-300 s (below kMinWindow_s).
inline constexpr double kMinDecorrelationLength_m = 1e-3;
/// Largest multipath decorrelation distance (m): 1 km, beyond any reflector geometry near an
/// antenna (the pattern repeats over ~0.19 m of travel).
inline constexpr double kMaxDecorrelationLength_m = 1e3;
/// Largest ratio of carrier-phase to code multipath: 10; phase multipath is a small fraction
/// (~0.01) of code multipath (a quarter wavelength at most against metres).
inline constexpr double kMaxPhaseMultipathRatio = 10.0;
/// Smallest Doppler sigma (Hz) a scenario may state besides 0 (= noiseless): 1e-6 Hz ~ 0.2 um/s.
inline constexpr double kMinDopplerSigma_Hz = 1e-6;
/// Largest Doppler sigma (Hz) and carrier-to-noise density (dB-Hz) a scenario may state.
inline constexpr double kMaxDopplerSigma_Hz = 1.0e3;
inline constexpr double kMaxCn0_dBHz = 100.0;

// --- Receiver and transmitter clocks ------------------------------------------------------
/// Clock bias (m): 1e6 m ~ 3.3 ms, above the +-1 ms a receiver steers its clock to.
inline constexpr double kMaxClockBias_m = 1.0e6;
/// Clock drift (m/s): 1e4 m/s ~ 33 ppm, above any TCXO (0.5-10 ppm).
inline constexpr double kMaxClockDrift_m_s = 1.0e4;

/// Largest distance (m) between a base position given in a config (or on the command line) and
/// the base file's APPROX POSITION XYZ: 1 km. Receivers write an SPP (metres to tens of
/// metres) or a surveyed point there; a kilometre apart is a wrong station or a sign slip, and
/// 866 km ran to a trajectory 866 km off with only generic warnings.
inline constexpr double kMaxBaseHeaderOffset_m = 1000.0;
/// Largest distance (m) between the base position a run uses (given, or the header's APPROX
/// POSITION XYZ) and a single-point solution (SPP) of the base's own observations: 100 m. An
/// SPP from broadcast orbits and clocks with Klobuchar and Saastamoinen is within ~10 m (the
/// median over epochs with PDOP <= 10 that the check takes, docs/ls.md "Base position"); a base
/// 100 m off is a wrong point (another station or pillar, a typo, a wrong header) and shifts
/// every single-difference solution by as much.
inline constexpr double kMaxBaseSppOffset_m = 100.0;

// --- Time ----------------------------------------------------------------------------------
/// Longest recording or simulated drive (s): 7 days.
inline constexpr double kMaxDuration_s = 7.0 * 86400.0;
/// Shortest averaging or fit window (s): 1 ms, ten samples of the fastest IMU (10 kHz); a
/// shorter window holds no sample, and 1e-300 s made the init loop step ~6e300 times.
inline constexpr double kMinWindow_s = 1e-3;
/// Smallest interval between graph nodes (s): 1 ms; below, the node count explodes.
inline constexpr double kMinNodeInterval_s = 1e-3;
/// IMU sample rate range (Hz).
inline constexpr double kMinImuRate_Hz = 1.0;
inline constexpr double kMaxImuRate_Hz = 10000.0;

// Truth side (src/sim): what the simulator's models are built for, not what a user's data
// may hold.
/// IMU rate of a simulated scenario (Hz): the span of navigation IMUs the simulator models
/// (ADIS16465, automotive presets); the exact increments were checked at 200 and 400 Hz
/// (docs/imu.md); outside it the scenario describes another sensor class.
inline constexpr double kMinSimImuRate_Hz = 100.0;
inline constexpr double kMaxSimImuRate_Hz = 400.0;
/// GNSS epoch rate of a simulated scenario (Hz): 0.01 Hz (a 100 s interval, above the 30 s of
/// any archive) to 20 Hz; 1e-9 Hz failed only in the RINEX writer (INTERVAL beyond F10.3).
inline constexpr double kMinSimGnssRate_Hz = 0.01;
inline constexpr double kMaxSimGnssRate_Hz = 20.0;
/// Survey error and phase-centre offset of a simulated base or pseudolite (m, each ENU
/// component): a surveyed antenna is off by cm to m; 10 m is a wrong point, not a survey.
inline constexpr double kMaxSimSurveyError_m = 10.0;

}  // namespace plnav::limits
