#include "graph.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <Eigen/Dense>

#include "plnav/core/constants.hpp"
#include "plnav/core/error.hpp"
#include "plnav/core/geodesy.hpp"
#include "plnav/core/limits.hpp"

namespace plnav::fgo::detail {

using Eigen::Matrix3d;
using Eigen::Vector3d;

StateBlocks blocks_from_state(const NavState& s, const Vector3d& origin) {
  StateBlocks b;
  Eigen::Map<Vector3d> p(b.pose);
  Eigen::Map<Eigen::Quaterniond> q(b.pose + 3);
  Eigen::Map<Eigen::Matrix<double, 9, 1>> m(b.motion);
  p = s.p_ecef_m - origin;
  q = s.q_eb.normalized();
  m << s.v_ecef_m_s, s.bg_rad_s, s.ba_m_s2;
  return b;
}

NavState state_from_blocks(const StateBlocks& b, double t_s, const Vector3d& origin) {
  NavState s;
  s.t_s = t_s;
  s.p_ecef_m = origin + Eigen::Map<const Vector3d>(b.pose);
  s.q_eb = Eigen::Map<const Eigen::Quaterniond>(b.pose + 3).normalized();
  s.v_ecef_m_s = Eigen::Map<const Vector3d>(b.motion);
  s.bg_rad_s = Eigen::Map<const Vector3d>(b.motion + 3);
  s.ba_m_s2 = Eigen::Map<const Vector3d>(b.motion + 6);
  return s;
}

void validate_imu(const std::vector<ImuSample>& imu, const FgoOptions& opt,
                  SmootherReport& report) {
  opt.validate();
  if (imu.size() < 2) throw InputError("fuse: fewer than two IMU samples");
  for (size_t k = 0; k < imu.size(); ++k) {
    const ImuSample& s = imu[k];
    if (!std::isfinite(s.t_s) || !s.gyro_rad_s.allFinite() || !s.accel_m_s2.allFinite())
      throw InputError("fuse: IMU sample " + std::to_string(k) + " is not finite (NaN/Inf)");
    if (!(s.gyro_rad_s.cwiseAbs().maxCoeff() <= limits::kMaxGyro_rad_s) ||
        !(s.accel_m_s2.cwiseAbs().maxCoeff() <= limits::kMaxAccel_m_s2)) {
      std::ostringstream os;
      os.precision(12);
      os << "fuse: IMU sample " << k << " at t = " << s.t_s << " s: angular rate "
         << s.gyro_rad_s.cwiseAbs().maxCoeff() << " rad/s or specific force "
         << s.accel_m_s2.cwiseAbs().maxCoeff() << " m/s^2 outside the limits ("
         << limits::kMaxGyro_rad_s << " rad/s, " << limits::kMaxAccel_m_s2 << " m/s^2, limits.hpp)";
      throw InputError(os.str());
    }
    if (k == 0) continue;
    const double dt = s.t_s - imu[k - 1].t_s;
    if (!(dt > 0.0)) {
      std::ostringstream os;
      os.precision(12);
      os << "fuse: IMU time not strictly increasing at sample " << k << " (t = " << s.t_s
         << " s after " << imu[k - 1].t_s << " s)";
      throw InputError(os.str());
    }
    if (dt > opt.max_imu_gap_error_s) {
      std::ostringstream os;
      os.precision(12);
      os << "fuse: IMU gap of " << dt << " s after t = " << imu[k - 1].t_s
         << " s is longer than max_imu_gap_error_s = " << opt.max_imu_gap_error_s << " s";
      throw InputError(os.str());
    }
    if (dt > opt.max_imu_gap_s) {
      ++report.imu_gaps_bridged;
      report.longest_imu_gap_s = std::max(report.longest_imu_gap_s, dt);
    }
  }
  if (report.imu_gaps_bridged > 0) {
    std::ostringstream os;
    os << report.imu_gaps_bridged << " IMU gap(s) longer than " << opt.max_imu_gap_s
       << " s bridged by holding the mean of the samples either side (longest "
       << report.longest_imu_gap_s << " s)";
    report.warnings.push_back(os.str());
  }
}

void validate_inputs(const std::vector<ImuSample>& imu, const std::vector<PositionFix>& fixes,
                     const FgoOptions& opt, SmootherReport& report) {
  validate_imu(imu, opt, report);
  for (size_t k = 0; k < fixes.size(); ++k) {
    const PositionFix& f = fixes[k];
    const std::string where = "fuse: position " + std::to_string(k);
    if (!std::isfinite(f.t_s) || !f.p_ant_ecef_m.allFinite() || !f.cov_ecef_m2.allFinite())
      throw InputError(where + " is not finite (NaN/Inf)");
    if (k > 0 && !(f.t_s > fixes[k - 1].t_s))
      throw InputError(where + ": time not strictly increasing");
    Eigen::LLT<Matrix3d> llt(0.5 * (f.cov_ecef_m2 + f.cov_ecef_m2.transpose()));
    if (llt.info() != Eigen::Success || (f.cov_ecef_m2.diagonal().array() <= 0.0).any())
      throw InputError(where + ": covariance not positive definite (zero or negative sigma)");
    if (!f.has_velocity) continue;
    if (!f.v_ant_ecef_m_s.allFinite() || !f.cov_v_ecef_m2_s2.allFinite())
      throw InputError(where + ": velocity is not finite (NaN/Inf)");
    Eigen::LLT<Matrix3d> llt_v(0.5 * (f.cov_v_ecef_m2_s2 + f.cov_v_ecef_m2_s2.transpose()));
    if (llt_v.info() != Eigen::Success || (f.cov_v_ecef_m2_s2.diagonal().array() <= 0.0).any())
      throw InputError(where + ": velocity covariance not positive definite");
  }
}

std::vector<double> fix_times(const std::vector<PositionFix>& fixes) {
  std::vector<double> t;
  t.reserve(fixes.size());
  for (const PositionFix& f : fixes)
    t.push_back(f.t_s);
  return t;
}

std::vector<Anchor> anchors_of(const std::vector<PositionFix>& fixes) {
  std::vector<Anchor> a;
  a.reserve(fixes.size());
  for (const PositionFix& f : fixes)
    a.push_back({f.t_s, true, f.p_ant_ecef_m});
  return a;
}

std::vector<Node> make_nodes(const std::vector<ImuSample>& imu, const std::vector<double>& times,
                             const FgoOptions& opt, SmootherReport& report) {
  std::vector<Node> nodes;
  const double t_first = imu.front().t_s, t_last = imu.back().t_s;
  for (size_t k = 0; k < times.size(); ++k) {
    const double t = times[k];
    if (t < t_first || t > t_last) {
      ++report.positions_outside_imu;
      continue;
    }
    if (!nodes.empty() && t - nodes.back().t_s < limits::kMinNodeInterval_s) {
      ++report.positions_duplicate;
      continue;
    }
    if (!nodes.empty()) {
      const double gap = t - nodes.back().t_s;
      const int extra = static_cast<int>(std::ceil(gap / opt.max_node_interval_s - 1e-9)) - 1;
      const double t0 = nodes.back().t_s;
      for (int e = 1; e <= extra; ++e) {
        nodes.push_back({t0 + gap * e / (extra + 1), -1});
        ++report.extra_nodes;
      }
    }
    nodes.push_back({t, static_cast<int>(k)});
    ++report.positions_used;
  }
  if (report.positions_outside_imu > 0)
    report.warnings.push_back(std::to_string(report.positions_outside_imu) +
                              " position epoch(s) outside the IMU time span skipped");
  if (report.positions_duplicate > 0)
    report.warnings.push_back(std::to_string(report.positions_duplicate) +
                              " position epoch(s) within 1 ms of the previous one skipped");
  if (report.positions_used < 2)
    throw InputError("fuse: fewer than two position epochs inside the IMU time span (" +
                     std::to_string(report.positions_used) + " of " + std::to_string(times.size()) +
                     "): nothing to fuse");
  return nodes;
}

size_t ImuCursor::seek(double t) {
  // Walk forwards for a short step (the common case: consecutive node intervals); otherwise a
  // binary search, so that a cursor started in the middle of a long stream (one per build
  // thread) does not scan it from the beginning. Both give the same index.
  constexpr size_t kWalk = 64;
  const bool walk = idx_ < imu_.size() && imu_[idx_].t_s <= t &&
                    (idx_ + kWalk >= imu_.size() || imu_[idx_ + kWalk].t_s > t);
  if (!walk) {
    const auto it = std::upper_bound(imu_.begin(), imu_.end(), t,
                                     [](double v, const ImuSample& s) { return v < s.t_s; });
    idx_ = it == imu_.begin() ? 0 : static_cast<size_t>(it - imu_.begin()) - 1;
    return idx_;
  }
  while (idx_ + 1 < imu_.size() && imu_[idx_ + 1].t_s <= t)
    ++idx_;
  return idx_;
}

ImuSample ImuCursor::at(double t) {
  const size_t i = seek(t);
  if (i + 1 >= imu_.size() || t <= imu_[i].t_s) {
    ImuSample s = imu_[i];
    s.t_s = t;
    return s;
  }
  const ImuSample &a = imu_[i], &b = imu_[i + 1];
  const double u = (t - a.t_s) / (b.t_s - a.t_s);
  ImuSample s;
  s.t_s = t;
  s.gyro_rad_s = a.gyro_rad_s + u * (b.gyro_rad_s - a.gyro_rad_s);
  s.accel_m_s2 = a.accel_m_s2 + u * (b.accel_m_s2 - a.accel_m_s2);
  return s;
}

std::shared_ptr<Preintegration> ImuCursor::integrate(double t0, double t1, const Vector3d& bg,
                                                     const Vector3d& ba, const ImuNoise& noise,
                                                     bool keep_samples, bool with_covariance) {
  auto p = std::make_shared<Preintegration>(noise, bg, ba, keep_samples, with_covariance);
  ImuSample prev = at(t0);
  size_t i = seek(t0) + 1;
  for (; i < imu_.size() && imu_[i].t_s < t1; ++i) {
    const ImuSample& s = imu_[i];
    if (s.t_s > prev.t_s)
      p->integrate(s.t_s - prev.t_s, 0.5 * (prev.gyro_rad_s + s.gyro_rad_s),
                   0.5 * (prev.accel_m_s2 + s.accel_m_s2));
    prev = s;
  }
  const ImuSample end = at(t1);
  if (t1 > prev.t_s)
    p->integrate(t1 - prev.t_s, 0.5 * (prev.gyro_rad_s + end.gyro_rad_s),
                 0.5 * (prev.accel_m_s2 + end.accel_m_s2));
  return p;
}

namespace {

std::string time_text(double t_s) {
  std::ostringstream os;
  os.precision(12);
  os << t_s;
  return os.str();
}

}  // namespace

void check_state(const NavState& s, const std::string& what) {
  const std::string where = "fuse: " + what + " at t = " + time_text(s.t_s) + " s";
  if (!std::isfinite(s.t_s) || !s.p_ecef_m.allFinite() || !s.v_ecef_m_s.allFinite() ||
      !s.q_eb.coeffs().allFinite() || !s.bg_rad_s.allFinite() || !s.ba_m_s2.allFinite())
    throw InputError(where + " is not finite (NaN/Inf)");
  if (std::abs(s.q_eb.norm() - 1.0) > 1e-3)
    throw InputError(where + ": attitude quaternion is not a unit quaternion");
  const double h = llh_from_ecef(s.p_ecef_m).h_m;
  if (!(h >= limits::kMinHeight_m && h <= limits::kMaxHeight_m))
    throw InputError(where + ": height " + std::to_string(h) + " m outside [" +
                     std::to_string(limits::kMinHeight_m) + ", " +
                     std::to_string(limits::kMaxHeight_m) + "] m (limits.hpp)");
  if (!(s.v_ecef_m_s.norm() <= limits::kMaxSpeed_m_s))
    throw InputError(where + ": speed " + std::to_string(s.v_ecef_m_s.norm()) +
                     " m/s above the limit " + std::to_string(limits::kMaxSpeed_m_s) + " m/s");
  if (!(s.bg_rad_s.cwiseAbs().maxCoeff() <= limits::kMaxGyro_rad_s) ||
      !(s.ba_m_s2.cwiseAbs().maxCoeff() <= limits::kMaxAccel_m_s2))
    throw InputError(where + ": IMU bias outside the IMU range limits (limits.hpp)");
}

NavState propagate_state(const NavState& s, double t, ImuCursor& cursor, const FgoOptions& opt) {
  if (std::abs(t - s.t_s) < 1e-9) {
    NavState x = s;
    x.t_s = t;
    return x;
  }
  const double t0 = std::min(s.t_s, t), t1 = std::max(s.t_s, t);
  const auto p = cursor.integrate(t0, t1, s.bg_rad_s, s.ba_m_s2, opt.noise);
  NavState x;
  if (t > s.t_s) {
    x = predict(s, *p, opt, t);
  } else {
    // Backwards: find x at t whose forward prediction is s (fixed-point iteration; the map is
    // nearly the identity plus p + v dt, so a few steps reach double precision).
    x = s;
    x.t_s = t;
    const double dt = t1 - t0;
    for (int it = 0; it < 8; ++it) {
      const NavState y = predict(x, *p, opt, s.t_s);
      if (!y.p_ecef_m.allFinite() || !y.q_eb.coeffs().allFinite()) break;
      x.q_eb = (s.q_eb * y.q_eb.conjugate() * x.q_eb).normalized();
      const Vector3d dv = s.v_ecef_m_s - y.v_ecef_m_s;
      x.v_ecef_m_s += dv;
      x.p_ecef_m += (s.p_ecef_m - y.p_ecef_m) - dv * dt;
    }
  }
  if (!x.p_ecef_m.allFinite() || !x.v_ecef_m_s.allFinite() || !x.q_eb.coeffs().allFinite())
    throw InputError("fuse: the IMU-propagated state between t = " + time_text(t0) + " s and t = " +
                     time_text(t1) + " s is not finite: check the IMU samples in that span");
  return x;
}

void check_init_offset(const NavState& x0, const Vector3d& p_ant, const FgoOptions& opt) {
  const double off = (antenna_position(x0, opt.lever_arm_frd_m) - p_ant).norm();
  if (!(off <= limits::kMaxInitOffset_m))
    throw InputError("fuse: the initial state's antenna at t = " + time_text(x0.t_s) + " s is " +
                     std::to_string(off) + " m from the first position, more than " +
                     "limits::kMaxInitOffset_m = " + std::to_string(limits::kMaxInitOffset_m) +
                     " m: wrong init position or wrong positions file");
}

NavState state_at_first_node(const NavState& init, double t0, ImuCursor& cursor,
                             const std::vector<ImuSample>& imu, const FgoOptions& opt) {
  check_state(init, "initial state");
  // Outside the IMU span only constant velocity is known: carry the state to its edge.
  NavState x = init;
  const double t_edge = std::clamp(init.t_s, imu.front().t_s, imu.back().t_s);
  x.p_ecef_m += x.v_ecef_m_s * (t_edge - init.t_s);
  x.t_s = t_edge;
  x = propagate_state(x, t0, cursor, opt);
  x.t_s = t0;
  check_state(x, "initial state propagated to the first node");
  return x;
}

Vector3d earth_rate(const FgoOptions& opt) {
  return opt.earth_rotation ? Vector3d(0.0, 0.0, kOmegaEarth_rad_s) : Vector3d::Zero();
}

NavState predict(const NavState& s, const Preintegration& p, const FgoOptions& opt, double t_j) {
  EcefPva a;
  a.R_eb = s.q_eb.toRotationMatrix();
  a.p_ecef_m = s.p_ecef_m;
  a.v_ecef_m_s = s.v_ecef_m_s;
  const EcefPva b =
      p.predict(a, s.bg_rad_s, s.ba_m_s2, normal_gravity_ecef(s.p_ecef_m), earth_rate(opt));
  NavState out = s;
  out.t_s = t_j;
  out.q_eb = Eigen::Quaterniond(b.R_eb).normalized();
  out.p_ecef_m = b.p_ecef_m;
  out.v_ecef_m_s = b.v_ecef_m_s;
  return out;
}

std::unique_ptr<ImuFactor> make_imu_factor(std::shared_ptr<const Preintegration> p,
                                           const NavState& at_i, const FgoOptions& opt) {
  return std::make_unique<ImuFactor>(std::move(p), normal_gravity_ecef(at_i.p_ecef_m),
                                     earth_rate(opt));
}

std::unique_ptr<BiasRandomWalkFactor> make_bias_factor(double dt_s, const FgoOptions& opt) {
  return std::make_unique<BiasRandomWalkFactor>(dt_s, opt.noise.gyro_bias_rw_rad_s2_sqrt_hz,
                                                opt.noise.accel_bias_rw_m_s3_sqrt_hz);
}

std::unique_ptr<PositionFactor> make_position_factor(const PositionFix& f, const FgoOptions& opt,
                                                     const Vector3d& origin) {
  return std::make_unique<PositionFactor>(
      f.p_ant_ecef_m - origin, f.cov_ecef_m2 * opt.position_cov_scale, opt.lever_arm_frd_m);
}

std::unique_ptr<VelocityFactor> make_velocity_factor(const PositionFix& f, const FgoOptions& opt,
                                                     const Vector3d& omega_b_rad_s) {
  return std::make_unique<VelocityFactor>(f.v_ant_ecef_m_s, f.cov_v_ecef_m2_s2, opt.lever_arm_frd_m,
                                          omega_b_rad_s);
}

std::unique_ptr<PriorFactor> make_prior_factor(const NavState& s, const FgoOptions& opt,
                                               const Vector3d& origin) {
  const PriorSigmas& ps = opt.prior;
  Eigen::Matrix<double, 15, 1> sig;
  sig << Vector3d::Constant(ps.position_m), ps.roll_pitch_rad, ps.roll_pitch_rad, ps.yaw_rad,
      Vector3d::Constant(ps.velocity_m_s), Vector3d::Constant(ps.gyro_bias_rad_s),
      Vector3d::Constant(ps.accel_bias_m_s2);
  const StateBlocks b = blocks_from_state(s, origin);
  return std::make_unique<PriorFactor>(
      b.pose, b.motion, Eigen::Matrix<double, 15, 15>(sig.array().square().matrix().asDiagonal()));
}

std::unique_ptr<ceres::LossFunction> make_loss(const FgoOptions& opt) {
  return make_loss(opt.loss, opt.loss_scale);
}

std::unique_ptr<ceres::LossFunction> make_loss(RobustLoss loss, double scale) {
  switch (loss) {
    case RobustLoss::kHuber:
      return std::make_unique<ceres::HuberLoss>(scale);
    case RobustLoss::kCauchy:
      return std::make_unique<ceres::CauchyLoss>(scale);
    case RobustLoss::kNone:
      break;
  }
  return nullptr;
}

std::vector<NavState> initial_values(const std::vector<Node>& nodes,
                                     const std::vector<Anchor>& fixes,
                                     const std::vector<std::shared_ptr<Preintegration>>& pre,
                                     const NavState& init, const FgoOptions& opt,
                                     std::vector<unsigned char>* anchored) {
  std::vector<NavState> x(nodes.size());
  if (anchored) anchored->assign(nodes.size(), 0);
  x[0] = init;
  x[0].t_s = nodes[0].t_s;
  for (size_t k = 1; k < nodes.size(); ++k) {
    x[k] = predict(x[k - 1], *pre[k - 1], opt, nodes[k].t_s);
    if (!x[k].p_ecef_m.allFinite() || !x[k].v_ecef_m_s.allFinite() ||
        !x[k].q_eb.coeffs().allFinite())
      throw InputError("fuse: the IMU-propagated state between t = " + time_text(nodes[k - 1].t_s) +
                       " s and t = " + time_text(nodes[k].t_s) +
                       " s is not finite: check the IMU samples in that span");
    if (nodes[k].fix < 0 || !fixes[nodes[k].fix].valid) continue;
    // Position from the fix; velocity from the neighbouring fixes (dead-reckoned velocity and
    // position drift quickly with a MEMS IMU; the attitude is kept from the gyros).
    const Anchor& f = fixes[nodes[k].fix];
    x[k].p_ecef_m = f.p_ant_ecef_m - x[k].q_eb.toRotationMatrix() * opt.lever_arm_frd_m;
    if (anchored) (*anchored)[k] |= 1;
    const int a = nodes[k].fix - 1, b = nodes[k].fix + 1;
    if (a >= 0 && b < static_cast<int>(fixes.size()) && fixes[a].valid && fixes[b].valid &&
        fixes[b].t_s - fixes[a].t_s < 3.0) {
      x[k].v_ecef_m_s =
          (fixes[b].p_ant_ecef_m - fixes[a].p_ant_ecef_m) / (fixes[b].t_s - fixes[a].t_s);
      if (anchored) (*anchored)[k] |= 2;
    }
  }
  return x;
}

ceres::Solver::Options solver_options(const FgoOptions& opt, bool window) {
  ceres::Solver::Options so;
  // A window holds ~150 parameters: dense wins there (bench/fgo_bench.cpp).
  so.linear_solver_type = window ? ceres::DENSE_NORMAL_CHOLESKY : opt.batch_linear_solver;
  so.max_num_iterations = window ? opt.window_iterations : opt.max_iterations;
  so.num_threads = window ? 1 : opt.num_threads;
  so.function_tolerance = window ? opt.window_function_tolerance : opt.function_tolerance;
  so.gradient_tolerance = opt.gradient_tolerance;
  so.parameter_tolerance = opt.parameter_tolerance;
  so.initial_trust_region_radius = opt.initial_trust_region_radius;
  return so;
}

Matrix3d antenna_cov_enu(const NavState& s, const Eigen::Matrix<double, 6, 6>& cov_pose,
                         const Vector3d& lever) {
  Eigen::Matrix<double, 3, 6> J;
  J.leftCols<3>().setIdentity();
  J.rightCols<3>() = -s.q_eb.toRotationMatrix() * so3::hat(lever);
  const Vector3d p = antenna_position(s, lever);
  const Matrix3d R = rot_enu_from_ecef(llh_from_ecef(p));
  return R * J * cov_pose * J.transpose() * R.transpose();
}

Vector3d antenna_std_enu(const NavState& s, const Eigen::Matrix<double, 6, 6>& cov_pose,
                         const Vector3d& lever) {
  return antenna_cov_enu(s, cov_pose, lever).diagonal().cwiseMax(0.0).cwiseSqrt();
}

ceres::Problem::Options chain_problem_options() {
  ceres::Problem::Options po;
  po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  return po;
}

}  // namespace plnav::fgo::detail
