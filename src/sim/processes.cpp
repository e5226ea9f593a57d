#include "plnav/sim/processes.hpp"

#include <cmath>

#include <algorithm>

namespace plnav::sim {

double GaussMarkov::step(double dt_s, double w) {
  const double phi = std::exp(-dt_s / p_.tau_s);
  // sqrt(1 - phi^2) via -expm1(-2 dt / tau) keeps precision for dt << tau.
  const double drive = p_.sigma_m * std::sqrt(-std::expm1(-2.0 * dt_s / p_.tau_s));
  x_m_ = phi * x_m_ + drive * w;
  return x_m_;
}

Eigen::Matrix2d ClockProcess::step_covariance(double dt_s) const {
  const double qb = p_.bias_rw_m_sqrt_s * p_.bias_rw_m_sqrt_s;
  const double qd = p_.drift_rw_m_s_sqrt_s * p_.drift_rw_m_s_sqrt_s;
  Eigen::Matrix2d q;
  q << qb * dt_s + qd * dt_s * dt_s * dt_s / 3.0, qd * dt_s * dt_s / 2.0, qd * dt_s * dt_s / 2.0,
      qd * dt_s;
  return q;
}

void ClockProcess::step(double dt_s, double w1, double w2) {
  // Deterministic part: the offset integrates the drift over the step.
  bias_m_ += drift_m_s_ * dt_s;
  const Eigen::Matrix2d q = step_covariance(dt_s);
  if (q(0, 0) <= 0.0 && q(1, 1) <= 0.0) return;
  // Lower Cholesky factor by hand: q may be singular (only one of the densities non-zero).
  const double l00 = std::sqrt(q(0, 0));
  const double l10 = l00 > 0.0 ? q(1, 0) / l00 : 0.0;
  const double l11 = std::sqrt(std::max(0.0, q(1, 1) - l10 * l10));
  bias_m_ += l00 * w1;
  drift_m_s_ += l10 * w1 + l11 * w2;
}

double ReceiverClock::step(double dt_s, double w1, double w2) {
  clock_.step(dt_s, w1, w2);
  double jump_m = 0.0;
  if (behaviour_ == ClockBehaviour::kMsJumps &&
      std::abs(clock_.bias_m()) > clock_jump_threshold_m())
    jump_m = clock_.bias_m() > 0.0 ? -clock_jump_m() : clock_jump_m();
  clock_.add_bias_m(jump_m);
  if (behaviour_ == ClockBehaviour::kSteered) steer();
  return jump_m;
}

}  // namespace plnav::sim
