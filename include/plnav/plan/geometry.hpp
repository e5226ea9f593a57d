#pragma once
/// @file geometry.hpp
/// The planner's geometry: the sky per epoch, the points of the area, and per (point, epoch)
/// sample the normal matrix of the signals plnav's LS would use there (satellites selected as
/// select_signals() does: the N highest GPS above the mask; plus the fixed pseudolites).
///
/// Rows are those of plnav's LS and DOP (gnss/dop.hpp): [-u^T, 1], u the unit vector (ECEF)
/// from the receiver to the transmitter; satellites at their transmit-time position rotated into
/// the ECEF frame of the reception (RangePrediction::tx_ecef_rx_frame_m), pseudolites at their
/// surveyed position. Elevations for the mask and the selection are those of
/// predict_satellite_range() (unrotated transmit-time position, ENU at the receiver).

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "plnav/core/constants.hpp"
#include "plnav/core/gps_time.hpp"
#include "plnav/core/sat_id.hpp"
#include "plnav/gnss/ephemeris.hpp"
#include "plnav/gnss/selection.hpp"
#include "plnav/gnss/sky_sectors.hpp"

namespace plnav::plan {

/// One satellite at one epoch.
struct SkySat {
  SatId id;
  /// Transmit-time position rotated into the ECEF frame of the reception (m): the LS row's
  /// transmitter position.
  Eigen::Vector3d tx_ecef_m = Eigen::Vector3d::Zero();
  /// Transmit-time position in the ECEF frame of its own instant (m): elevation and azimuth.
  Eigen::Vector3d elevation_ecef_m = Eigen::Vector3d::Zero();
};

/// The satellites of one epoch (receiver time tag, GPS time scale).
struct SkyEpoch {
  GpsTime time;
  std::vector<SkySat> sats;
};

/// GPS satellites with a usable broadcast record at each epoch, predicted (geometric light time,
/// receiver clock 0) at the receiver position ref_ecef_m. Over a few hundred metres the
/// transmit time changes by microseconds (the satellite moves millimetres): one prediction per
/// epoch serves a whole area.
SkyEpoch sky_from_ephemeris(const EphemerisStore& store, const GpsTime& t,
                            const Eigen::Vector3d& ref_ecef_m);

/// A pseudolite, fixed or candidate.
struct Transmitter {
  std::string id;
  Eigen::Vector3d ecef_m = Eigen::Vector3d::Zero();  ///< Antenna phase centre, ECEF (m).
  double sigma_m = 0.5;  ///< Undifferenced code sigma (m), for the sigma3d_m metric.
};

/// Signal selection and weighting of the planned LS.
struct GeometryOptions {
  int max_gps = 4;  ///< N highest GPS above the mask; 0 = all.
  /// Satellite elevation mask (PLAN.yaml signals.elevation_mask_deg): by default `plnav ls`'s.
  double elev_mask_rad = kDefaultElevationMaskDeg * kDegToRad;
  /// False: DOP rows (unit weight). True: rows weighted as plnav's single-difference LS:
  /// sigma = sqrt(2) sigma_1, sigma_1^2 = a^2 + b^2 / sin^2(max(el, 5 deg)) for satellites and
  /// the pseudolite's sigma_m (so Q is the LS position covariance in m^2).
  bool weighted = false;
  double sat_sigma_a_m = 0.3, sat_sigma_b_m = 0.3;
  /// The rover's sky mask: azimuth sectors of obstruction over elev_mask_rad, the same at every
  /// point and epoch (PLAN.yaml signals.rover_sky_mask). A satellite below
  /// sector_mask_rad(rover_sky, elev_mask_rad, azimuth at the point) is not received, as the
  /// simulator hides it (sim::SkyMask); pseudolites are always received. Empty: the elevation
  /// mask only.
  std::vector<SkySector> rover_sky;
};

/// A symmetric 4x4 matrix (ENU-free, ECEF position + clock) in 10 numbers, upper triangle by
/// rows: 00 01 02 03 11 12 13 22 23 33. `solvable`: m holds Q = N^-1; else m holds N itself.
struct SampleState {
  double m[10] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  uint8_t solvable = 0;
  uint8_t n_signals = 0;  ///< Rows in N (saturates at 255).
};
using State = std::vector<SampleState>;

/// Index of (r, c) in SampleState::m.
constexpr int sym_index(int r, int c) {
  const int a = r < c ? r : c, b = r < c ? c : r;
  return a * 4 - a * (a - 1) / 2 + (b - a);
}

/// Points, samples and the base state (satellites + fixed pseudolites) of a plan.
struct Geometry {
  std::vector<Eigen::Vector3d> points_ecef_m;
  std::vector<Eigen::Vector3d> up_ecef;  ///< Geodetic up unit vector at each point.
  std::vector<size_t> point_begin;       ///< Samples of point p: [begin[p], begin[p+1]).
  std::vector<uint32_t> sample_epoch;    ///< Epoch index of each sample.
  std::vector<uint8_t> sample_n_sats;    ///< Satellites used at each sample.
  State base;                            ///< Satellites + fixed pseudolites.
  bool weighted = false;
  size_t n_samples() const { return sample_epoch.size(); }
  size_t n_points() const { return points_ecef_m.size(); }
};

/// Builds the geometry. own_epochs false: every point at every epoch; true: point i only at
/// epoch i (a trajectory with its own time tags; points and sky must have equal sizes).
/// Threads (0 = hardware) split the points.
Geometry build_geometry(const std::vector<Eigen::Vector3d>& points_ecef_m,
                        const std::vector<SkyEpoch>& sky, bool own_epochs,
                        const std::vector<Transmitter>& fixed_pls, const GeometryOptions& opt,
                        int threads = 0);

/// Weight (1/sigma^2, m^-2; 1 when unweighted) of a pseudolite row.
double pseudolite_weight(const Transmitter& pl, const GeometryOptions& opt);

/// Runs fn(begin, end) over [0, n) split into `threads` contiguous chunks on std::threads
/// (0 = hardware concurrency); chunk boundaries balance the given per-item costs when costs is
/// not empty.
void parallel_chunks(size_t n, int threads, const std::vector<size_t>& cumulative_cost,
                     const std::function<void(size_t, size_t, int)>& fn);
/// The number of threads parallel_chunks uses for a request (0 = hardware, at least 1).
int resolve_threads(int threads);

}  // namespace plnav::plan
