#pragma once
/// @file least_squares.hpp
/// Iterated weighted Gauss-Newton position + clock solution for one epoch of pseudoranges
/// (satellites and pseudolites), independent of any file format.
///
/// Each measurement row says: "observed_m = |tx_ecef_m - r| + correction_m + clock terms + e".
/// The caller folds every known model term into correction_m:
///  - undifferenced SPP: correction_m = -c*dt_sat + c*TGD + I + T (satellite clock, group
///    delay, ionosphere, troposphere), tx_ecef_m the satellite position at transmit time
///    already rotated into the ECEF frame of the reception time (Sagnac);
///  - single difference rover - base: observed_m = P_rover - P_base and
///    correction_m = -|tx - r_base| (+ optional residual atmosphere difference), so the
///    unknown clock is the relative clock c*(dt_rover - dt_base).
/// Unknowns: ECEF position (3), one common receiver clock (m), and one extra bias (m) per
/// distinct non-zero clock_group that appears in the epoch (e.g. a GPS-PL bias: the clock of
/// unsynchronised pseudolites in SPP, a receiver hardware-delay difference in single
/// differences; or a GPS-Galileo bias). Unknown order: x, y, z, clock, then the
/// extra groups in increasing group number.

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "plnav/core/constants.hpp"
#include "plnav/core/sat_id.hpp"
#include "plnav/gnss/dop.hpp"

namespace plnav {

struct PseudoliteConfig;

/// First clock group of the per-pseudolite clock unknowns (LsRunOptions::pl_clock_per_pl):
/// above the satellite-system groups (2 + system index).
inline constexpr int kPlClockGroupBase = 1000;

/// What sent a signal.
enum class TransmitterKind : uint8_t { kSatellite, kPseudolite };

/// One pseudorange (or single-differenced pseudorange) row of one epoch.
struct LsMeasurement {
  SatId id;  ///< RINEX id of the signal (a pseudolite appears under its configured id, e.g. E51).
  TransmitterKind kind = TransmitterKind::kSatellite;
  Eigen::Vector3d tx_ecef_m = Eigen::Vector3d::Zero();  ///< Transmitter position, ECEF (m).
  double observed_m = 0.0;    ///< Observed (or single-differenced) pseudorange (m).
  double correction_m = 0.0;  ///< Known model terms added to the geometric range (m).
  /// Measurement standard deviation (m). <= 0 or NaN: the solver's weighting model decides
  /// (elevation model for satellites, LsOptions::pl_sigma_m for pseudolites).
  double sigma_m = 0.0;
  /// Elevation (rad) used for weighting; NaN: computed from the current estimate at each
  /// iteration. Never used to drop a pseudolite.
  double elevation_rad = std::numeric_limits<double>::quiet_NaN();
  /// 0 = the common receiver clock only; k > 0 adds an extra bias unknown shared by all rows of
  /// group k (e.g. 1 = pseudolites with an inter-system bias, 2 = Galileo).
  int clock_group = 0;
  /// Pseudolites: the rover-side troposphere inside correction_m, T = tropo_per_m · range,
  /// evaluated at the linearisation point (tropo_at_linearisation_m). A tightly coupled user
  /// re-evaluates it at its own position. 0 for satellites.
  double tropo_per_m = 0.0;
  double tropo_at_linearisation_m = 0.0;

  // What the tightly coupled rows take from an LS row (ls_epoch.cpp fills them; the solver
  // ignores them; plnav/gnss/signal_rows.hpp).
  /// Doppler (Hz) of the code's own band and attribute (C1C -> D1C, C5Q -> D5Q) at the rover and
  /// (single differences) at the base; NaN when the file has no such column or value.
  double doppler_rover_hz = std::numeric_limits<double>::quiet_NaN();
  double doppler_base_hz = std::numeric_limits<double>::quiet_NaN();
  /// Carrier wavelength of the code's band (m), the one carrier smoothing uses; NaN for GLONASS
  /// FDMA and unknown bands.
  double wavelength_m = std::numeric_limits<double>::quiet_NaN();
  /// Satellite ECEF velocity (m/s) at transmit time, from the same broadcast state as
  /// tx_ecef_m and rotated into the reception frame like it; 0 for a pseudolite.
  Eigen::Vector3d tx_vel_ecef_m_s = Eigen::Vector3d::Zero();
  /// c · satellite clock drift (m/s, incl. the relativistic term) at transmit time; 0 for a PL.
  double sat_clock_drift_m_s = 0.0;
  /// The sigma (m) of the row as weighted at this pass: sigma_m when > 0, else the elevation
  /// model at elevation_rad; NaN when neither is known (an elevation-free bootstrap pass).
  double resolved_sigma_m = std::numeric_limits<double>::quiet_NaN();
  /// The pseudolite's configuration entry (id, clock model); null for a satellite. Points into
  /// LsInputs::pl_config, which must outlive the rows.
  const PseudoliteConfig* pl = nullptr;
};

/// What the χ² residual test does when it fails.
enum class Chi2Mode : uint8_t { kOff, kFlag, kReject };

/// Solver settings. Defaults are those documented in docs/ls.md.
struct LsOptions {
  /// Satellite elevation weighting sigma^2 = a^2 + b^2 / sin^2(el) (m). Defaults: a = b = 0.3 m
  /// for undifferenced code on L1 C/A (RTKLIB's default error model has the same shape).
  double sat_sigma_a_m = 0.3;
  double sat_sigma_b_m = 0.3;
  /// Elevation below which the elevation model is clamped (rad), so a satellite near the
  /// horizon gets a large but finite sigma.
  double min_weight_elevation_rad = 5.0 * kDegToRad;
  /// Pseudolite sigma (m): PLs sit near or below the rover horizon, so no elevation model.
  double pl_sigma_m = 0.5;
  /// Gauss-Newton converges only linearly when a pseudolite is a few tens of metres away and
  /// the residuals are metres (the range's curvature is then not negligible): contraction
  /// ratios of 0.3-0.4 per iteration were seen on the parking-lot example, so 10 iterations
  /// were not enough to reach convergence_m.
  int max_iterations = 30;
  /// Convergence: position + clock update norm (m) below this ends the iteration.
  double convergence_m = 1e-4;
  /// Start of the iteration (ECEF, m). Zero (the Earth centre) works for satellites; give an
  /// approximate position (e.g. the base) when pseudolites dominate.
  Eigen::Vector3d initial_ecef_m = Eigen::Vector3d::Zero();
  Chi2Mode chi2_mode = Chi2Mode::kFlag;
  /// False-alarm probability of the χ² test of the weighted residual square sum.
  double chi2_false_alarm = 1e-3;
  /// Scale the covariance by the a-posteriori variance factor v'Wv/(n-u) (only with
  /// redundancy). Off by default: with 1-3 redundant rows that factor is itself very noisy,
  /// and a factor graph needs covariances that are comparable from epoch to epoch.
  bool scale_by_variance_factor = false;
  /// Reciprocal condition number of the normal matrix below which the geometry is singular.
  double singular_rcond = 1e-12;
};

/// Why an epoch has (or has no) solution.
enum class LsStatus : uint8_t {
  kOk,                ///< Converged, χ² passed or not testable.
  kChi2Flagged,       ///< Converged but χ² test failed (Chi2Mode::kFlag): solution kept.
  kChi2Rejected,      ///< χ² test failed (Chi2Mode::kReject): no solution.
  kTooFewSignals,     ///< Fewer rows than unknowns.
  kSingularGeometry,  ///< Normal matrix (near) singular.
  kNotConverged,      ///< Iteration limit reached or diverged.
};
/// Lower-case status word as written in the CSV ("ok", "chi2_flagged", ...).
const char* to_string(LsStatus s);
/// True for statuses that carry a position (kOk, kChi2Flagged).
inline bool has_position(LsStatus s) {
  return s == LsStatus::kOk || s == LsStatus::kChi2Flagged;
}

/// Post-fit information about one measurement row.
struct LsResidual {
  SatId id;
  TransmitterKind kind = TransmitterKind::kSatellite;
  double residual_m = 0.0;     ///< observed - predicted at the solution (m).
  double sigma_m = 0.0;        ///< Sigma used (m).
  double elevation_rad = 0.0;  ///< Elevation at the solution (rad).
};

/// One epoch's solution.
struct LsSolution {
  LsStatus status = LsStatus::kTooFewSignals;
  Eigen::Vector3d p_ecef_m = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  /// Full covariance of the unknowns (m^2), order x, y, z, clock, extra biases (see file doc).
  /// From the a-priori sigmas unless LsOptions::scale_by_variance_factor.
  Eigen::MatrixXd covariance;
  double clock_m = std::numeric_limits<double>::quiet_NaN();  ///< Common receiver clock (m).
  std::vector<int> bias_groups;  ///< Groups of the extra bias unknowns, in unknown order.
  std::vector<double> bias_m;    ///< Extra biases (m), same order.
  std::vector<LsResidual> residuals;
  Dop dop;  ///< From the solved geometry (incl. extra bias columns), ENU at the solution.
  int n_sat = 0, n_pl = 0;  ///< Rows used per transmitter kind.
  int iterations = 0;
  int redundancy = 0;            ///< rows - unknowns.
  double chi2 = 0.0;             ///< Weighted residual square sum v'Wv.
  double chi2_threshold = 0.0;   ///< χ² quantile at 1 - false alarm (0 without redundancy).
  double variance_factor = 0.0;  ///< v'Wv/(n-u), 0 without redundancy.

  /// 3x3 ECEF position block of the covariance (m^2).
  Eigen::Matrix3d position_covariance() const { return covariance.topLeftCorner<3, 3>(); }
};

/// Sigma (m) that the weighting model gives a satellite at elevation el (rad).
double satellite_sigma_m(const LsOptions& opt, double elevation_rad);

/// A single difference combines two pseudoranges of equal sigma: its sigma is sqrt(2) times one
/// of them (the LS rows, the TC rows, the geometry planner).
inline constexpr double kSdSigmaFactor = 1.4142135623730951;  // sqrt(2), correctly rounded

/// Solves one epoch. Never throws on bad geometry: the status says what went wrong.
LsSolution solve_least_squares(const std::vector<LsMeasurement>& rows, const LsOptions& opt);

/// Upper quantile of the χ² distribution: x with P(X > x) = alpha for dof degrees of freedom.
double chi2_upper_quantile(int dof, double alpha);

}  // namespace plnav
