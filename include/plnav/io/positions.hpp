#pragma once
/// @file positions.hpp
/// Reading position measurements (antenna position + covariance per epoch) from the files a
/// user or another plnav stage provides: the `plnav ls` CSV, an RTKLIB .pos (llh or xyz form,
/// time as calendar or "week tow", GPST or UTC) and a plain CSV (comma, tab or space separated)
/// in ECEF, LLH or local ENU/NED metres with a stated origin, with per-row sigmas or a constant,
/// and any table of numbers through a column map (PositionReadOptions::layout,
/// position_layout.hpp). Every position must lie within limits::kMinHeight_m..kMaxHeight_m of the
/// ellipsoid and every sigma within limits::kMinPositionSigma_m..kMaxPositionSigma_m. Formats:
/// docs/io.md.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "plnav/core/geodesy.hpp"
#include "plnav/core/gps_time.hpp"
#include "plnav/io/flagged_epochs.hpp"
#include "plnav/io/position_layout.hpp"

namespace plnav {

/// One position fix of the GNSS/PL antenna.
struct PositionMeasurement {
  GpsTime time;
  Eigen::Vector3d p_ecef_m = Eigen::Vector3d::Zero();  ///< Antenna position, ECEF WGS84 (m).
  /// Covariance of p_ecef_m in ECEF (m^2). Meaningful only when has_cov.
  Eigen::Matrix3d cov_ecef_m2 = Eigen::Matrix3d::Zero();
  /// RTKLIB solution quality Q (1 fix, 2 float, 3 sbas, 4 dgps, 5 single, 6 ppp);
  /// 0 for a plnav "ok" epoch and for plain CSV rows.
  int quality = 0;
  /// True when the file gave a covariance (or sigmas) or an override supplied one.
  bool has_cov = false;
  /// The file's velocity of the epoch, ECEF (m/s), when has_velocity (an RTKLIB .pos with
  /// velocity columns, a plnav trajectory CSV): plnav fuse scores withheld fixes with it, the
  /// smoother never uses it.
  bool has_velocity = false;
  Eigen::Vector3d v_ecef_m_s = Eigen::Vector3d::Zero();
};

/// File formats read_positions understands.
enum class PositionFormat {
  kAuto,       ///< Detect from the content (header line / % comments).
  kPlnavLs,    ///< `plnav ls` CSV (header gps_week,gps_tow_s,x_m,...,status).
  kRtklibPos,  ///< RTKLIB .pos (llh or xyz; GPST calendar or week/tow time).
  kPlainCsv,   ///< Plain CSV with a header naming time, position and sigma columns.
  /// Numbers in the columns of PositionReadOptions::layout (a column map; no header needed).
  kColumnMap,
};

struct PositionReadOptions {
  PositionFormat format = PositionFormat::kAuto;
  /// Keep only epochs whose quality is in this list (empty: keep every quality).
  /// E.g. {1} keeps RTKLIB fixed solutions only. Dropped epochs are counted.
  std::vector<int> keep_quality;
  /// Drop epochs whose quality is in this list (applied after keep_quality).
  std::vector<int> skip_quality;
  /// When > 0: replace the covariance of every epoch by diag(sh^2, sh^2, su^2) in local ENU at the
  /// epoch's position (rotated to ECEF); sets has_cov. Horizontal / vertical sigma (m).
  double sigma_override_h_m = 0.0;
  double sigma_override_u_m = 0.0;
  /// When > 0: multiply every file covariance by scale^2 (sigma scale factor, DESIGN.md §4).
  double sigma_scale = 1.0;
  /// `plnav ls` CSV rows with status "ok" are kept, rows with no position (any other status)
  /// skipped and counted; rows with status "chi2_flagged" are used, skipped or down-weighted
  /// (covariance x kFlaggedCovScale) as this says (positions.chi2_flagged; flagged_epochs.hpp).
  FlaggedEpochs chi2_flagged = kDefaultFlaggedEpochs;
  /// > 0: `plnav ls` CSV rows whose pdop column is above this are skipped and counted
  /// (positions.max_pdop; as `plnav ls --max-pdop`). 0: no limit. A limit with a file that has
  /// no pdop (not a plnav LS CSV) is an InputError.
  double max_pdop = 0.0;
  /// Origin (geodetic lat/lon in degrees, ellipsoidal height in m) of a plain CSV whose positions
  /// are local ENU (columns e_m,n_m,u_m) or NED (n_m,e_m,d_m) metres; required for those, unused
  /// otherwise.
  std::optional<Llh> local_origin;
  /// Column map, time scale and offset, frame of a file that does not state them in a header
  /// (position_layout.hpp). layout.time_offset_s applies to every format.
  PositionLayout layout;
};

/// What a read did: how many data lines were seen and why some were not returned.
struct PositionReadReport {
  PositionFormat format = PositionFormat::kAuto;  ///< The format actually read.
  long data_lines = 0;                            ///< Non-comment, non-header lines seen.
  long kept = 0;                                  ///< Measurements returned.
  long skipped_status = 0;     ///< plnav ls rows without a position (status not ok/chi2_flagged).
  long skipped_quality = 0;    ///< Rows dropped by keep_quality / skip_quality.
  long skipped_pdop = 0;       ///< plnav ls rows with a PDOP above max_pdop.
  FlaggedEpochCounts flagged;  ///< chi2_flagged rows and what chi2_flagged did with them.
  /// GPS time (after time_offset_s) of the file's first epoch with a position, before the
  /// keep_quality, skip_quality, max_pdop and chi2_flagged filters; none without such an epoch.
  std::optional<GpsTime> first_position_time;
};

/// Reads positions, sorted by time as in the file. Throws plnav::InputError naming the file and
/// line for: an unreadable or empty file, a missing header, a wrong column count, a field that is
/// not a number (letters, NaN, Inf) in a kept row, non-positive sigmas, time that does not strictly
/// increase. Rows of a `plnav ls` CSV without a position are skipped and counted (their numbers
/// may be NaN or empty); rows above max_pdop and skipped chi2_flagged rows likewise — those and
/// the quality filter are the only skips.
std::vector<PositionMeasurement> read_positions(const std::string& path,
                                                const PositionReadOptions& opt = {},
                                                PositionReadReport* report = nullptr);

/// Converts RTKLIB's ENU standard deviations to an ENU covariance (m^2). RTKLIB writes the
/// off-diagonal terms as sign(c)*sqrt(|c|) (outsol.c, sqvar()), so c = sign(s)*s^2.
/// Inputs in metres as RTKLIB writes them: sdn sde sdu sdne sdeu sdun. Returns C in E,N,U order.
Eigen::Matrix3d rtklib_sd_to_cov_enu(double sdn, double sde, double sdu, double sdne, double sdeu,
                                     double sdun);

/// GPS - UTC (s, a whole number: 13 in 2005, 18 since 2017-01-01) at a UTC instant given as a
/// GpsTime holding the UTC calendar reading (no leap seconds applied). Table of the IERS
/// announcements up to 2017-01-01 (no leap second has been announced since).
double gps_minus_utc_s(const GpsTime& utc_reading);

/// ECEF covariance (m^2) from an ENU covariance at a point (C_ecef = R^T C_enu R with R =
/// ENU<-ECEF).
Eigen::Matrix3d cov_ecef_from_enu(const Eigen::Matrix3d& cov_enu_m2,
                                  const Eigen::Vector3d& at_ecef_m);
/// ENU covariance (m^2) from an ECEF covariance at a point.
Eigen::Matrix3d cov_enu_from_ecef(const Eigen::Matrix3d& cov_ecef_m2,
                                  const Eigen::Vector3d& at_ecef_m);

}  // namespace plnav
