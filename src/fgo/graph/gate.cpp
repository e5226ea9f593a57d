// Gross-outlier gate for position fixes (docs/fgo.md "Outlier gate"): height plausibility, then
// the Mahalanobis distance of each fix from an IMU prediction (a position/velocity Kalman filter
// whose mean is carried by the IMU and whose covariance grows with a white acceleration error;
// causal except that a fix only a constant-velocity check accepts waits for the next fix), so that
// a fix millions of metres off never reaches Ceres, while the covariance after a long outage is
// wide enough to accept the first honest fix after it.
#include <cmath>
#include <functional>
#include <optional>
#include <sstream>
#include <string>

#include <Eigen/Dense>

#include "graph.hpp"
#include "plnav/core/error.hpp"
#include "plnav/core/geodesy.hpp"
#include "plnav/core/limits.hpp"

namespace plnav::fgo::detail {

using Eigen::Matrix2d;
using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

/// Per-axis position/velocity transition and white-acceleration process noise (per unit q)
/// over T_s.
Matrix2d F_of(double T_s) {
  Matrix2d F;
  F << 1.0, T_s, 0.0, 1.0;
  return F;
}
Matrix2d Q_of(double T_s) {
  Matrix2d Q;
  Q << T_s * T_s * T_s / 3.0, T_s * T_s / 2.0, T_s * T_s / 2.0, T_s;
  return Q;
}

/// P after a per-axis position update with a fix of variance var_m2.
Matrix2d kalman_gain_update(const Matrix2d& P, double var_m2) {
  const double g_p = P(0, 0) / (P(0, 0) + var_m2), g_v = P(1, 0) / (P(0, 0) + var_m2);
  Matrix2d IKH;
  IKH << 1.0 - g_p, 0.0, -g_v, 1.0;
  return IKH * P;
}

/// The gate over fixes[order[0]], fixes[order[1]], ... (increasing times): start(k) is the
/// prediction's state at fix k's time (the first judged fix), advance(s, j, k) carries it from
/// fix j's time to fix k's with the IMU about the initial biases.
std::vector<bool> gate_core(const std::vector<PositionFix>& fixes, const std::vector<size_t>& order,
                            const std::function<NavState(size_t)>& start,
                            const std::function<NavState(const NavState&, size_t, size_t)>& advance,
                            const FgoOptions& opt, SmootherReport& report) {
  std::vector<bool> rejected(fixes.size(), false);
  std::vector<std::string> named;
  // Mean per-axis variance of a fix as the position factors weight it (m^2).
  auto var_m2_of = [&](const PositionFix& fx) {
    return fx.cov_ecef_m2.trace() / 3.0 * opt.position_cov_scale;
  };
  auto reject = [&](size_t k, const std::string& why) {
    rejected[k] = true;
    ++report.positions_rejected;
    std::ostringstream os;
    os.precision(12);
    os << "position " << k << " at t = " << fixes[k].t_s
       << " s rejected as a gross outlier: " << why;
    named.push_back(os.str());
  };
  NavState s;
  double t_prev = 0.0;
  size_t k_prev = 0;
  // Per-axis (isotropic) position/velocity covariance of the prediction.
  Matrix2d P;
  P << opt.prior.position_m * opt.prior.position_m, 0.0, 0.0,
      opt.prior.velocity_m_s * opt.prior.velocity_m_s;
  const double q = opt.gate_accel_sigma_m_s2 * opt.gate_accel_sigma_m_s2;
  bool started = false;
  // The two last accepted fixes, for the constant-velocity check below.
  struct Accepted {
    double t_s;
    Vector3d p_m;
    double var_m2;
  };
  std::vector<Accepted> last;
  long reanchored = 0;
  // A fix that only the constant-velocity check accepts waits here for the next fix: the gate
  // re-anchors only on two consecutive such fixes (one alone would let a single wrong fix, or
  // each step of a slow ramp of them, move the prediction onto it).
  struct Pending {
    size_t k;
    std::string why;     // its IMU-gate distance, for the rejection message
    Matrix2d P_updated;  // P after a Kalman update with it, had it been accepted
  };
  std::optional<Pending> pending;
  for (size_t k : order) {
    const PositionFix& f = fixes[k];
    const double h = llh_from_ecef(f.p_ant_ecef_m).h_m;
    if (!(h >= limits::kMinHeight_m && h <= limits::kMaxHeight_m)) {
      reject(k, "height " + std::to_string(h) + " m outside [" +
                    std::to_string(limits::kMinHeight_m) + ", " +
                    std::to_string(limits::kMaxHeight_m) + "] m (limits.hpp)");
      continue;
    }
    if (opt.gate_sigma <= 0.0) continue;
    if (!started) {
      s = start(k);
      check_init_offset(s, f.p_ant_ecef_m, opt);  // a wrong init would reject every fix
      t_prev = f.t_s;
      k_prev = k;
      started = true;
    } else if (f.t_s > t_prev + 1e-9) {
      const double T = f.t_s - t_prev;
      s = advance(s, k_prev, k);
      P = F_of(T) * P * F_of(T).transpose() + q * Q_of(T);
      t_prev = f.t_s;
      k_prev = k;
    }
    const Matrix3d C = f.cov_ecef_m2 * opt.position_cov_scale;
    const Vector3d r = f.p_ant_ecef_m - antenna_position(s, opt.lever_arm_frd_m);
    const double var_f = var_m2_of(f);
    // While a fix waits, the next one is judged with P as one interval after that fix (as if
    // it had updated the prediction): the wait is a suspect fix, not missing data, and must not
    // widen the gate (with P after two intervals a second wrong fix, 46 m the other way, passed
    // at < 10 sigma and pulled the prediction off, rejecting the next 6 honest fixes).
    const double T_wait_s = pending ? f.t_s - fixes[pending->k].t_s : 0.0;
    const Matrix2d P_gate =
        pending ? Matrix2d(F_of(T_wait_s) * pending->P_updated * F_of(T_wait_s).transpose() +
                           q * Q_of(T_wait_s))
                : P;
    const Matrix3d S = P_gate(0, 0) * Matrix3d::Identity() + C;
    const double d = std::sqrt(r.dot(S.ldlt().solve(r)));
    // The IMU-carried mean drifts without bound over hours: its attitude is dead reckoned about
    // the initial biases and never corrected (50 deg/h of heading on a MEMS gyro), and once a
    // fix is rejected every later one was (a 1 h drive lost its last 873 fixes). So a fix the
    // IMU prediction rejects is kept when it agrees with a constant-velocity prediction from
    // the last two accepted fixes (covariance from theirs and a white acceleration of
    // gate_accel_sigma_m_s2 over the span since their midpoint: q span^3 / 3, the same growth as
    // the IMU prediction's P, so after an outage this check is no wider than the IMU gate), and
    // the IMU prediction is re-anchored at it. A gross outlier fails both.
    bool cv_ok = false;
    // Formatted only for a fix that is held or rejected.
    auto why = [&] {
      std::ostringstream os;
      os.precision(4);
      os << r.norm() << " m from the IMU prediction, " << d << " sigma (gate " << opt.gate_sigma
         << " sigma)";
      return os.str();
    };
    if (!(d <= opt.gate_sigma) && last.size() == 2 && last[1].t_s > last[0].t_s &&
        f.t_s > last[1].t_s + 1e-9) {
      const double dt_a = last[1].t_s - last[0].t_s, T = f.t_s - last[1].t_s;
      const double u = T / dt_a, span = T + 0.5 * dt_a;
      const double var_acc = q * span * span * span / 3.0;
      const double var_cv =
          last[1].var_m2 * (1.0 + u) * (1.0 + u) + last[0].var_m2 * u * u + var_acc + var_f;
      const Vector3d v_cv_m_s = (last[1].p_m - last[0].p_m) / dt_a;
      const Vector3d pred = last[1].p_m + v_cv_m_s * T;
      cv_ok = (f.p_ant_ecef_m - pred).norm() / std::sqrt(var_cv) <= opt.gate_sigma;
      if (cv_ok && pending) {
        // The second consecutive fix the IMU prediction rejects and the constant-velocity one
        // accepts confirms the waiting fix only if the two agree with each other: their
        // displacement against the constant velocity over T1_s (variance built as var_cv:
        // both fixes', the velocity's times T1_s^2, q T1_s^3 / 3). Two wrong fixes each within
        // the constant-velocity check (46 m +x then 46 m -x) are not a step. T1_s must be at
        // least the duplicate interval of make_nodes: the re-anchored velocity divides by it.
        const PositionFix& f1 = fixes[pending->k];
        const double T1_s = f.t_s - f1.t_s;
        const double var_1 = var_m2_of(f1);
        const double var_v = (last[0].var_m2 + last[1].var_m2) / (dt_a * dt_a);
        const double var_12 = var_f + var_1 + var_v * T1_s * T1_s + q * T1_s * T1_s * T1_s / 3.0;
        const double d_12 =
            (f.p_ant_ecef_m - f1.p_ant_ecef_m - v_cv_m_s * T1_s).norm() / std::sqrt(var_12);
        if (!(T1_s >= limits::kMinNodeInterval_s)) {
          reject(pending->k, pending->why + "; the next fix, " + std::to_string(T1_s) +
                                 " s after it, is too close to confirm it");
          pending.reset();
        } else if (!(d_12 <= opt.gate_sigma)) {
          std::ostringstream os;
          os.precision(4);
          os << pending->why << "; the next fix disagreed with it by " << d_12 << " sigma";
          reject(pending->k, os.str());
          pending.reset();
        }
      }
      if (cv_ok && !pending) {
        // Judged on its own; P_gate after the rejection above was P as one interval after
        // the rejected fix, so a second wrong fix does not pass the widened IMU gate either.
        pending = Pending{k, why() + "; only a constant-velocity prediction agreed",
                          kalman_gain_update(P, var_f)};
        continue;
      }
      if (cv_ok) {
        // Confirmed: both are kept, the prediction re-anchored here.
        ++reanchored;
        last.erase(last.begin());
        last.push_back(
            {fixes[pending->k].t_s, fixes[pending->k].p_ant_ecef_m, var_m2_of(fixes[pending->k])});
        pending.reset();
        const double T1_s = f.t_s - last[1].t_s;
        s.p_ecef_m += r;  // the antenna onto the fix (same attitude, so the same lever)
        s.v_ecef_m_s = (f.p_ant_ecef_m - last[1].p_m) / T1_s;
        P << var_f, 0.0, 0.0, 2.0 * var_f / (T1_s * T1_s);
      }
    }
    if (pending) {  // not followed by a second agreeing fix: it was a wrong one
      reject(pending->k, pending->why);
      pending.reset();
    }
    if (!(d <= opt.gate_sigma) && !cv_ok) {
      reject(k, why());
      continue;
    }
    if (last.size() == 2) last.erase(last.begin());
    last.push_back({f.t_s, f.p_ant_ecef_m, var_f});
    if (cv_ok) continue;
    // Kalman update of position and velocity (scalar per axis with the mean fix variance).
    const double g_p = P(0, 0) / (P(0, 0) + var_f), g_v = P(1, 0) / (P(0, 0) + var_f);
    s.p_ecef_m += g_p * r;
    s.v_ecef_m_s += g_v * r;
    P = kalman_gain_update(P, var_f);
  }
  if (pending) reject(pending->k, pending->why);  // the last fix: no second one to agree
  if (reanchored > 0)
    report.warnings.push_back(
        "outlier gate: the IMU prediction drifted from the fixes and was re-anchored " +
        std::to_string(reanchored) +
        " time(s) (those fixes agreed with a constant-velocity prediction and were kept)");
  const size_t shown = std::min<size_t>(named.size(), 10);
  for (size_t i = 0; i < shown; ++i)
    report.warnings.push_back(named[i]);
  if (named.size() > shown)
    report.warnings.push_back("... and " + std::to_string(named.size() - shown) +
                              " more positions rejected as gross outliers");
  return rejected;
}

}  // namespace

std::vector<bool> gate_fixes(const std::vector<ImuSample>& imu,
                             const std::vector<PositionFix>& fixes, const NavState& init,
                             const FgoOptions& opt, SmootherReport& report) {
  std::vector<size_t> order;
  for (size_t k = 0; k < fixes.size() && fixes[k].t_s <= imu.back().t_s; ++k)
    if (fixes[k].t_s >= imu.front().t_s) order.push_back(k);
  ImuCursor cursor(imu);
  auto start = [&](size_t k) { return state_at_first_node(init, fixes[k].t_s, cursor, imu, opt); };
  // Only the increments are used: no covariance (a third of the preintegration work).
  auto advance = [&](const NavState& s, size_t j, size_t k) {
    return predict(s,
                   *cursor.integrate(fixes[j].t_s, fixes[k].t_s, s.bg_rad_s, s.ba_m_s2, opt.noise,
                                     false, false),
                   opt, fixes[k].t_s);
  };
  return gate_core(fixes, order, start, advance, opt, report);
}

std::vector<bool> gate_fixes(const BatchChain& c, const std::vector<PositionFix>& fixes,
                             const FgoOptions& opt, SmootherReport& report) {
  // The chain's intervals were integrated about x0's biases, the biases the gate predicts with.
  std::vector<size_t> order, node_of_fix(fixes.size(), 0);
  for (size_t n = 0; n < c.nodes.size(); ++n)
    if (c.nodes[n].fix >= 0) {
      order.push_back(static_cast<size_t>(c.nodes[n].fix));
      node_of_fix[static_cast<size_t>(c.nodes[n].fix)] = n;
    }
  auto carry = [&](NavState s, size_t from_node, size_t to_node) {
    for (size_t n = from_node; n < to_node; ++n)
      s = predict(s, *c.pre[n], opt, c.nodes[n + 1].t_s);
    return s;
  };
  auto start = [&](size_t k) { return carry(c.x0, 0, node_of_fix[k]); };
  auto advance = [&](const NavState& s, size_t j, size_t k) {
    return carry(s, node_of_fix[j], node_of_fix[k]);
  };
  return gate_core(fixes, order, start, advance, opt, report);
}

}  // namespace plnav::fgo::detail
