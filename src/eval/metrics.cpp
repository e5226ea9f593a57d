#include "plnav/eval/metrics.hpp"

#include <algorithm>
#include <cmath>

#include "plnav/core/geodesy.hpp"

namespace plnav {

ErrorSeries compute_errors(const std::vector<TrajectoryPoint>& estimate,
                           const std::vector<TrajectoryPoint>& reference, const ErrorOptions& opt,
                           const std::string& name) {
  ErrorSeries s;
  s.name = name;
  s.estimates = static_cast<long>(estimate.size());
  for (const TrajectoryPoint& e : estimate) {
    if ((opt.start && e.time < *opt.start) || (opt.end && e.time > *opt.end)) {
      ++s.outside_window;
      continue;
    }
    const std::optional<Eigen::Vector3d> p_true =
        interpolate_position(reference, e.time, opt.interp);
    if (!p_true) {
      ++s.outside_truth;
      continue;
    }
    EpochError x;
    x.time = e.time;
    x.err_enu_m = rot_enu_from_ecef(llh_from_ecef(*p_true)) * (e.p_ecef_m - *p_true);
    x.err_2d_m = x.err_enu_m.head<2>().norm();
    x.err_3d_m = x.err_enu_m.norm();
    x.has_dop = e.has_dop;
    x.pdop = e.pdop, x.hdop = e.hdop, x.vdop = e.vdop;
    if (e.has_velocity) {
      const std::optional<Eigen::Vector3d> v_true =
          interpolate_velocity(reference, e.time, opt.interp);
      if (v_true) {
        x.has_velocity = true;
        x.v_err_enu_m_s = rot_enu_from_ecef(llh_from_ecef(*p_true)) * (e.v_ecef_m_s - *v_true);
        x.v_err_2d_m_s = x.v_err_enu_m_s.head<2>().norm();
        x.v_err_3d_m_s = x.v_err_enu_m_s.norm();
      }
    }
    s.epochs.push_back(x);
  }
  return s;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return Metrics::kNaN;
  std::sort(v.begin(), v.end());
  const double h = (static_cast<double>(v.size()) - 1.0) * std::clamp(p, 0.0, 100.0) / 100.0;
  const size_t lo = static_cast<size_t>(std::floor(h));
  const size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

namespace {

void velocity_metrics(const ErrorSeries& s, Metrics& m) {
  double ss2 = 0.0, ss3 = 0.0, max2 = 0.0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  long n = 0;
  for (const EpochError& x : s.epochs) {
    if (!x.has_velocity) continue;
    ss2 += x.v_err_2d_m_s * x.v_err_2d_m_s;
    ss3 += x.v_err_3d_m_s * x.v_err_3d_m_s;
    max2 = std::max(max2, x.v_err_2d_m_s);
    sum += x.v_err_enu_m_s;
    ++n;
  }
  m.v_epochs = n;
  if (n == 0) return;
  const double dn = static_cast<double>(n);
  m.v_rmse_2d_m_s = std::sqrt(ss2 / dn);
  m.v_rmse_3d_m_s = std::sqrt(ss3 / dn);
  m.v_max_2d_m_s = max2;
  m.v_mean_enu_m_s = sum / dn;
}

}  // namespace

Metrics compute_metrics(const ErrorSeries& s) {
  Metrics m;
  m.epochs = static_cast<long>(s.epochs.size());
  m.outside_truth = s.outside_truth;
  if (s.epochs.empty()) return m;
  std::vector<double> e2, e3;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double ss2 = 0, ss3 = 0, dp = 0, dh = 0, dv = 0;
  long ndop = 0;
  for (const EpochError& x : s.epochs) {
    e2.push_back(x.err_2d_m);
    e3.push_back(x.err_3d_m);
    ss2 += x.err_2d_m * x.err_2d_m;
    ss3 += x.err_3d_m * x.err_3d_m;
    sum += x.err_enu_m;
    if (x.has_dop) {
      dp += x.pdop, dh += x.hdop, dv += x.vdop;
      ++ndop;
    }
  }
  const double n = static_cast<double>(m.epochs);
  auto mean = [n](const std::vector<double>& v) {
    double a = 0;
    for (double x : v)
      a += x;
    return a / n;
  };
  m.mae_2d_m = mean(e2);
  m.mae_3d_m = mean(e3);
  m.max_2d_m = *std::max_element(e2.begin(), e2.end());
  m.max_3d_m = *std::max_element(e3.begin(), e3.end());
  m.rmse_2d_m = std::sqrt(ss2 / n);
  m.rmse_3d_m = std::sqrt(ss3 / n);
  m.p95_2d_m = percentile(e2, 95.0);
  m.p95_3d_m = percentile(e3, 95.0);
  m.mean_enu_m = sum / n;
  if (ndop > 0) {
    m.mean_pdop = dp / ndop, m.mean_hdop = dh / ndop, m.mean_vdop = dv / ndop;
  }
  velocity_metrics(s, m);
  return m;
}

}  // namespace plnav
