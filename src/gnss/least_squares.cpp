#include "plnav/gnss/least_squares.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "plnav/core/constants.hpp"
#include "plnav/core/geodesy.hpp"
#include "plnav/gnss/elevation_variance.hpp"

namespace plnav {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
/// Below this geocentric radius (m) an estimate is not yet near the Earth surface (the iteration
/// may start at the Earth centre), so elevations from it mean nothing.
constexpr double kMinSurfaceRadius_m = 6.0e6;
/// An estimate beyond this radius (m) has diverged (GNSS orbits are at ~2.6e7 m).
constexpr double kMaxRadius_m = 1.0e8;

/// The linearised system at one estimate.
struct Linearisation {
  Eigen::MatrixXd H;      ///< n x k design matrix.
  Eigen::VectorXd v;      ///< observed - predicted (m).
  Eigen::VectorXd sigma;  ///< Sigma per row (m).
  Eigen::VectorXd el;     ///< Elevation per row (rad), NaN when unknown.
  bool ok = true;         ///< False when a transmitter sits on the estimate.
};

Linearisation linearise(const std::vector<LsMeasurement>& rows, const std::vector<int>& groups,
                        const Eigen::VectorXd& state, const LsOptions& opt) {
  const auto n = static_cast<Eigen::Index>(rows.size());
  const Eigen::Index k = state.size();
  Linearisation L;
  L.H.setZero(n, k);
  L.v.resize(n);
  L.sigma.resize(n);
  L.el.resize(n);
  const Eigen::Vector3d r = state.head<3>();
  // Geodetic up direction at the estimate, for elevations the caller did not give.
  const bool near_surface = r.norm() > kMinSurfaceRadius_m;
  Eigen::Vector3d up = Eigen::Vector3d::Zero();
  if (near_surface) up = rot_enu_from_ecef(llh_from_ecef(r)).row(2).transpose();
  for (Eigen::Index i = 0; i < n; ++i) {
    const LsMeasurement& m = rows[static_cast<size_t>(i)];
    const Eigen::Vector3d d = m.tx_ecef_m - r;
    const double rho = d.norm();
    if (!(rho > 1e-3)) {
      L.ok = false;
      return L;
    }
    const Eigen::Vector3d u = d / rho;
    double pred = rho + m.correction_m + state(3);
    L.H.block<1, 3>(i, 0) = -u.transpose();
    L.H(i, 3) = 1.0;
    if (m.clock_group != 0) {
      const auto g = std::lower_bound(groups.begin(), groups.end(), m.clock_group) - groups.begin();
      pred += state(4 + g);
      L.H(i, 4 + g) = 1.0;
    }
    L.v(i) = m.observed_m - pred;
    double el = m.elevation_rad;
    if (std::isnan(el) && near_surface) el = std::asin(std::clamp(u.dot(up), -1.0, 1.0));
    L.el(i) = el;
    double s = m.sigma_m;
    if (!(s > 0.0)) {
      if (m.kind == TransmitterKind::kPseudolite) {
        s = opt.pl_sigma_m;
      } else {
        // Unknown elevation (first iteration from the Earth centre): zenith weight.
        s = satellite_sigma_m(opt, std::isnan(el) ? kPi / 2 : el);
      }
    }
    L.sigma(i) = s;
  }
  return L;
}

/// Weighted normal matrix and its reciprocal condition number.
double normal_matrix(const Linearisation& L, Eigen::MatrixXd& N, Eigen::MatrixXd& HtW) {
  HtW = L.H.transpose() * L.sigma.cwiseInverse().cwiseAbs2().asDiagonal();
  N = HtW * L.H;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(N, Eigen::EigenvaluesOnly);
  const double lmax = es.eigenvalues().maxCoeff();
  return lmax > 0.0 ? es.eigenvalues().minCoeff() / lmax : 0.0;
}

}  // namespace

const char* to_string(LsStatus s) {
  switch (s) {
    case LsStatus::kOk:
      return "ok";
    case LsStatus::kChi2Flagged:
      return "chi2_flagged";
    case LsStatus::kChi2Rejected:
      return "chi2_rejected";
    case LsStatus::kTooFewSignals:
      return "too_few_signals";
    case LsStatus::kSingularGeometry:
      return "singular_geometry";
    case LsStatus::kNotConverged:
      return "not_converged";
  }
  return "unknown";
}

double satellite_sigma_m(const LsOptions& opt, double elevation_rad) {
  return std::sqrt(elevation_variance_m2(opt.sat_sigma_a_m, opt.sat_sigma_b_m,
                                         opt.min_weight_elevation_rad, elevation_rad));
}

LsSolution solve_least_squares(const std::vector<LsMeasurement>& rows, const LsOptions& opt) {
  LsSolution sol;
  std::vector<int> groups;
  for (const auto& m : rows) {
    if (m.kind == TransmitterKind::kPseudolite)
      ++sol.n_pl;
    else
      ++sol.n_sat;
    if (m.clock_group != 0) groups.push_back(m.clock_group);
  }
  std::sort(groups.begin(), groups.end());
  groups.erase(std::unique(groups.begin(), groups.end()), groups.end());
  sol.bias_groups = groups;
  const auto k = static_cast<Eigen::Index>(4 + groups.size());
  const auto n = static_cast<Eigen::Index>(rows.size());
  sol.redundancy = static_cast<int>(n - k);
  if (n < k) {
    sol.status = LsStatus::kTooFewSignals;
    return sol;
  }

  Eigen::VectorXd state = Eigen::VectorXd::Zero(k);
  state.head<3>() = opt.initial_ecef_m;
  Linearisation L;
  Eigen::MatrixXd N, HtW;
  bool converged = false;
  for (int it = 1; it <= opt.max_iterations; ++it) {
    sol.iterations = it;
    L = linearise(rows, groups, state, opt);
    if (!L.ok || normal_matrix(L, N, HtW) < opt.singular_rcond) {
      sol.status = LsStatus::kSingularGeometry;
      return sol;
    }
    const Eigen::VectorXd dx = N.ldlt().solve(HtW * L.v);
    state += dx;
    if (!state.allFinite() || state.head<3>().norm() > kMaxRadius_m) break;
    if (dx.norm() < opt.convergence_m) {
      converged = true;
      break;
    }
  }
  if (!converged) {
    sol.status = LsStatus::kNotConverged;
    return sol;
  }
  // Residuals, covariance and DOP at the solution itself.
  L = linearise(rows, groups, state, opt);
  if (!L.ok || normal_matrix(L, N, HtW) < opt.singular_rcond) {
    sol.status = LsStatus::kSingularGeometry;
    return sol;
  }
  sol.covariance = N.ldlt().solve(Eigen::MatrixXd::Identity(k, k));
  sol.chi2 = (L.v.array() / L.sigma.array()).square().sum();
  if (sol.redundancy > 0) {
    sol.variance_factor = sol.chi2 / sol.redundancy;
    if (opt.scale_by_variance_factor) sol.covariance *= sol.variance_factor;
  }
  sol.p_ecef_m = state.head<3>();
  sol.clock_m = state(3);
  for (Eigen::Index g = 4; g < k; ++g)
    sol.bias_m.push_back(state(g));
  sol.residuals.reserve(rows.size());
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto& m = rows[static_cast<size_t>(i)];
    sol.residuals.push_back({m.id, m.kind, L.v(i), L.sigma(i), L.el(i)});
  }
  sol.dop = dop_from_geometry(L.H, sol.p_ecef_m);
  sol.status = LsStatus::kOk;
  if (sol.redundancy > 0 && opt.chi2_mode != Chi2Mode::kOff) {
    sol.chi2_threshold = chi2_upper_quantile(sol.redundancy, opt.chi2_false_alarm);
    if (sol.chi2 > sol.chi2_threshold) {
      sol.status =
          opt.chi2_mode == Chi2Mode::kReject ? LsStatus::kChi2Rejected : LsStatus::kChi2Flagged;
    }
  }
  return sol;
}

}  // namespace plnav
