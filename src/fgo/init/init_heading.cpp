// Heading of a start without significant motion in the first fixes (docs/fgo.md
// "Initialisation"): the IMU dead-reckoned from rest in a level frame of unknown yaw traces the
// trajectory up to a rotation about the vertical; each later fix gives that rotation as the
// angle between its displacement and the dead-reckoned one, if their lengths agree (a position
// jump does not). The heading is the robust (weighted circular) median of the candidates.
#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "init_detail.hpp"
#include "plnav/core/constants.hpp"
#include "plnav/core/geodesy.hpp"
#include "plnav/core/median.hpp"

namespace plnav::fgo::detail {

using Eigen::Matrix3d;
using Eigen::Vector2d;
using Eigen::Vector3d;

Matrix3d triad(const Vector3d& f_b, const Vector3d& f_n, const Vector3d& fwd_n) {
  auto frame = [](const Vector3d& a, const Vector3d& b) {
    const Vector3d t1 = a.normalized();
    const Vector3d t2 = t1.cross(b).normalized();
    Matrix3d M;
    M << t1, t2, t1.cross(t2);
    return M;
  };
  return frame(f_n, fwd_n) * frame(f_b, Vector3d::UnitX()).transpose();
}

namespace {

/// Dead reckoning from rest: at most this long after the IMU leaves rest (s) a fix can start
/// the candidates (a MEMS dead reckoning from rest drifts metres within ~30 s).
constexpr double kHeadingDeadReckoningSpan_s = 30.0;
/// Tolerance of the dead-reckoned distance: 0.5 * a * t^2 with a = 0.1 m/s^2 (10 mg: a MEMS
/// accelerometer bias that leveling cancels until the vehicle turns, plus a leveling error of
/// ~0.5 deg), added to 3 sigma of the two positions.
constexpr double kDeadReckoningAccelTol_m_s2 = 0.1;
/// Its expected size (2 mg) in the sigma of a candidate's heading.
constexpr double kDeadReckoningAccelSigma_m_s2 = 0.02;
constexpr double kHeadingSigmaFloor_rad = 2.0 * kDegToRad;
constexpr double kRestMeanShift_m_s2 = 0.05;

struct Candidate {
  double yaw_rad, sigma_rad;
};

double wrap(double a) {
  return std::remainder(a, 2.0 * kPi);
}

/// Weighted median of values with weights (both non-empty, same size).
double weighted_median(std::vector<std::pair<double, double>> vw) {
  std::sort(vw.begin(), vw.end());
  double total = 0.0, acc = 0.0;
  for (const auto& p : vw)
    total += p.second;
  for (const auto& p : vw) {
    acc += p.second;
    if (acc >= 0.5 * total) return p.first;
  }
  return vw.back().first;
}

/// Weighted circular median (weights 1/sigma^2) about the most precise candidate, its robust
/// spread and the heading sigma.
void robust_heading(const std::vector<Candidate>& c, StartHeading& h) {
  const auto best = std::min_element(
      c.begin(), c.end(), [](const auto& a, const auto& b) { return a.sigma_rad < b.sigma_rad; });
  std::vector<std::pair<double, double>> d;
  for (const Candidate& k : c)
    d.emplace_back(wrap(k.yaw_rad - best->yaw_rad), 1.0 / (k.sigma_rad * k.sigma_rad));
  const double med = weighted_median(d);
  for (auto& p : d)
    p.first = std::abs(wrap(p.first - med));
  h.spread_rad = c.size() > 1 ? 1.4826 * weighted_median(d) : 0.0;
  h.yaw_rad = wrap(best->yaw_rad + med);
  h.sigma_rad = std::max({kHeadingSigmaFloor_rad, best->sigma_rad, h.spread_rad});
  h.candidates = static_cast<int>(c.size());
  h.observable = true;
}

/// Mean specific force and whether the IMU stays quiet, window by window from t0: the end of
/// the rest (first window that is not quiet, or the end of the IMU). One pass over the samples.
double rest_end(const std::vector<ImuSample>& imu, double t0, const AutoInitOptions& opt,
                Vector3d& mean_f) {
  size_t i = 0;
  while (i < imu.size() && imu[i].t_s < t0)
    ++i;
  Vector3d sum_f = Vector3d::Zero();
  int total = 0;
  double w0 = t0;
  while (i < imu.size()) {
    ImuWindowStats st;
    Vector3d sa = Vector3d::Zero(), sa2 = sa, sg = sa, sg2 = sa;
    for (; i < imu.size() && imu[i].t_s <= w0 + opt.static_window_s; ++i, ++st.n) {
      sa += imu[i].accel_m_s2;
      sa2 += imu[i].accel_m_s2.cwiseAbs2();
      sg += imu[i].gyro_rad_s;
      sg2 += imu[i].gyro_rad_s.cwiseAbs2();
    }
    if (st.n == 0) break;
    st.mean_accel_m_s2 = sa / st.n;
    st.std_accel_m_s2 = (sa2 / st.n - st.mean_accel_m_s2.cwiseAbs2()).cwiseMax(0.0).cwiseSqrt();
    st.mean_gyro_rad_s = sg / st.n;
    st.std_gyro_rad_s = (sg2 / st.n - st.mean_gyro_rad_s.cwiseAbs2()).cwiseMax(0.0).cwiseSqrt();
    if (!st.quiet(opt)) break;
    // A steady acceleration is quiet in variance too: the mean force must stay that of rest
    // (5 sigma of the window means, at least 0.05 m/s^2 = 5 mg).
    if (total > 0) {
      const Vector3d shift = (st.mean_accel_m_s2 - sum_f / total).cwiseAbs();
      const Vector3d tol = (5.0 * st.std_accel_m_s2 / std::sqrt(static_cast<double>(st.n)))
                               .cwiseMax(kRestMeanShift_m_s2);
      if ((shift.array() > tol.array()).any()) break;
    }
    sum_f += sa;
    total += st.n;
    w0 += opt.static_window_s;
  }
  if (total > 0) mean_f = sum_f / total;
  return std::min(w0, imu.back().t_s);
}

}  // namespace

StartHeading start_heading(const std::vector<ImuSample>& imu, const std::vector<PositionFix>& fixes,
                           size_t f0, const AutoInitOptions& opt, bool imu_at_rest,
                           double v_unc_m_s) {
  StartHeading h;
  const double t0 = fixes[f0].t_s;
  Vector3d f_rest = imu_window_stats(imu, t0, opt.static_window_s).mean_accel_m_s2;
  const double t_m = imu_at_rest ? rest_end(imu, t0, opt, f_rest) : t0;
  h.rest_s = t_m - t0;
  const EnuFrame enu(fixes[f0].p_ant_ecef_m);
  const Matrix3d R_enu = enu.rot_enu_ecef();
  auto horiz_sigma = [&](const PositionFix& f) {
    const Matrix3d C = R_enu * f.cov_ecef_m2 * R_enu.transpose();
    return std::sqrt(0.5 * (C(0, 0) + C(1, 1)));
  };
  // Start position: per-axis median of the fixes at rest (a jump at rest does not move it).
  std::vector<double> e, n, s;
  for (size_t k = f0; k < fixes.size() && (k == f0 || fixes[k].t_s <= t_m); ++k) {
    const Vector3d p = enu.enu_from_ecef(fixes[k].p_ant_ecef_m);
    e.push_back(p.x());
    n.push_back(p.y());
    s.push_back(horiz_sigma(fixes[k]));
  }
  const size_t n_rest = e.size();
  const Vector2d origin(upper_median(e), upper_median(n));
  const double sigma_origin = 1.2533 * upper_median(s) / std::sqrt(static_cast<double>(n_rest));
  auto displacement = [&](size_t k) {  // (north, east) from the start (m)
    const Vector3d p = enu.enu_from_ecef(fixes[k].p_ant_ecef_m);
    return Vector2d(p.y() - origin.y(), p.x() - origin.x());
  };
  for (size_t k = f0; k < fixes.size(); ++k)
    h.largest_move_m = std::max(h.largest_move_m, displacement(k).norm());
  // A fix at rest that is min_displacement_m (and 3 sigma) off the start is a jump.
  for (size_t k = f0; k < f0 + n_rest; ++k)
    if (displacement(k).norm() >
        std::max(opt.min_displacement_m, 3.0 * std::hypot(s[k - f0], sigma_origin)))
      ++h.rejected;

  // Dead reckoning in the level frame L (NED with the body's yaw at t0 as north): attitude from
  // t0 by the gyro, re-levelled at t_m (yaw kept); velocity and position from rest at t_m.
  const double g = f_rest.norm();
  Matrix3d R = triad(f_rest, Vector3d(0.0, 0.0, -g), Vector3d::UnitX());
  Vector3d v = Vector3d::Zero(), r = Vector3d::Zero();
  size_t i = 0;
  while (i < imu.size() && imu[i].t_s < t0)
    ++i;
  bool moving = false;
  double t_prev = i < imu.size() ? imu[i].t_s : t0;
  std::vector<Candidate> cand;
  double t_first = -1.0;
  const double t_end = std::min(t_m + kHeadingDeadReckoningSpan_s, imu.back().t_s);
  for (size_t k = f0 + n_rest; k < fixes.size(); ++k) {
    const double tk = fixes[k].t_s;
    if (tk > (t_first < 0.0 ? t_end : std::min(t_end, t_first + opt.fit_window_s))) break;
    for (; i < imu.size() && imu[i].t_s <= tk; ++i) {
      const double dt = imu[i].t_s - t_prev;
      t_prev = imu[i].t_s;
      const Vector3d w = imu[i].gyro_rad_s * dt;
      if (w.norm() > 0.0) R = R * Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
      if (!moving && imu[i].t_s >= t_m) {
        R = triad(f_rest, Vector3d(0.0, 0.0, -g), R.col(0));
        moving = true;
        continue;
      }
      if (!moving) continue;
      const Vector3d a = R * imu[i].accel_m_s2 + Vector3d(0.0, 0.0, g);
      r += (v + 0.5 * a * dt) * dt;
      v += a * dt;
    }
    const Vector2d d = displacement(k), rd = r.head<2>();
    if (d.norm() < opt.min_displacement_m) continue;
    const double dt = tk - t_m;
    const double sigma_pair = std::hypot(horiz_sigma(fixes[k]), sigma_origin);
    const double tol =
        3.0 * sigma_pair + v_unc_m_s * dt + 0.5 * kDeadReckoningAccelTol_m_s2 * dt * dt;
    if (std::abs(d.norm() - rd.norm()) > tol) {
      ++h.rejected;
      continue;
    }
    const double err =
        std::hypot(sigma_pair, v_unc_m_s * dt + 0.5 * kDeadReckoningAccelSigma_m_s2 * dt * dt);
    const double len = std::max(std::min(d.norm(), rd.norm()), 1e-3);
    cand.push_back({std::atan2(d.y(), d.x()) - std::atan2(rd.y(), rd.x()), std::atan2(err, len)});
    if (t_first < 0.0) t_first = tk;
  }
  if (!cand.empty()) {
    h.imu_checked = true;
    robust_heading(cand, h);
    return h;
  }
  // No candidate the IMU confirms: the displacement directions alone (body x along the track),
  // from the first fix after the rest that moved min_displacement_m, over fit_window_s.
  t_first = -1.0;
  for (size_t k = f0 + n_rest; k < fixes.size() && fixes[k].t_s <= imu.back().t_s; ++k) {
    const Vector2d d = displacement(k);
    if (t_first >= 0.0 && fixes[k].t_s > t_first + opt.fit_window_s) break;
    if (d.norm() < opt.min_displacement_m) continue;
    if (t_first < 0.0) t_first = fixes[k].t_s;
    cand.push_back(
        {std::atan2(d.y(), d.x()),
         std::max(3.0 * kDegToRad,
                  std::atan2(std::sqrt(2.0) * std::hypot(horiz_sigma(fixes[k]), sigma_origin),
                             d.norm()))});
  }
  if (!cand.empty()) robust_heading(cand, h);
  return h;
}

}  // namespace plnav::fgo::detail
