#pragma once
/// @file processes.hpp
/// Stochastic error processes of the observation simulator: first-order Gauss-Markov
/// (multipath) and a two-state receiver / transmitter clock (bias + drift with random walks).
///
/// Neither class draws random numbers: each step takes standard-normal samples from the caller.
/// That keeps the processes testable against closed forms and lets the simulator decide how the
/// reproducible random stream is split among signals (same seed -> same bytes).

#include <Eigen/Core>

#include "plnav/sim/receiver_class.hpp"

namespace plnav::sim {

/// Parameters of a stationary first-order Gauss-Markov process.
struct GaussMarkovParams {
  double sigma_m = 0.0;  ///< Steady-state standard deviation (m). 0 disables the process.
  double tau_s = 1.0;    ///< Correlation time (s), > 0: autocorrelation exp(-|lag| / tau).
};

/// x(t + dt) = phi x(t) + sigma sqrt(1 - phi^2) w, phi = exp(-dt / tau), w ~ N(0, 1).
/// This is the exact discretisation of dx/dt = -x/tau + sqrt(2 sigma^2 / tau) n(t): the
/// process stays stationary with variance sigma^2 for any step length dt.
class GaussMarkov {
 public:
  GaussMarkov() = default;
  explicit GaussMarkov(const GaussMarkovParams& p) : p_(p) {}
  /// Draws the initial state from the stationary distribution: x0 = sigma * w0.
  void start(double w0) { x_m_ = p_.sigma_m * w0; }
  /// Advances by dt_s (>= 0) with the standard-normal sample w; returns the new value (m).
  double step(double dt_s, double w);
  double value_m() const { return x_m_; }
  const GaussMarkovParams& params() const { return p_; }

 private:
  GaussMarkovParams p_;
  double x_m_ = 0.0;
};

/// Clock error parameters, in metres of range (c * seconds), so they add to pseudoranges.
/// State: offset b (m) and drift d (m/s). Continuous model: db/dt = d + sqrt(q_b) n_b,
/// dd/dt = sqrt(q_d) n_d (white frequency noise plus random-walk frequency noise).
struct ClockParams {
  double bias_m = 0.0;               ///< Offset at the start of the simulation (m).
  double drift_m_s = 0.0;            ///< Drift at the start (m/s); 1 m/s = 3.34 ns/s.
  double bias_rw_m_sqrt_s = 0.0;     ///< Offset random walk density sqrt(q_b) (m/sqrt(s)).
  double drift_rw_m_s_sqrt_s = 0.0;  ///< Drift random walk density sqrt(q_d) (m/s/sqrt(s)).
};

/// A clock integrating ClockParams exactly over each step (the discrete covariance of the
/// integrated random walk: Q = [[q_b dt + q_d dt^3/3, q_d dt^2/2], [q_d dt^2/2, q_d dt]]).
class ClockProcess {
 public:
  ClockProcess() = default;
  explicit ClockProcess(const ClockParams& p) : p_(p), bias_m_(p.bias_m), drift_m_s_(p.drift_m_s) {}
  /// Advances by dt_s (>= 0) with two independent standard-normal samples.
  void step(double dt_s, double w1, double w2);
  double bias_m() const { return bias_m_; }
  double drift_m_s() const { return drift_m_s_; }
  /// Discrete process noise covariance of one step (m^2, m^2/s, m^2/s^2).
  Eigen::Matrix2d step_covariance(double dt_s) const;
  /// Steps the offset by delta_m (a clock jump) / sets the drift (steering).
  void add_bias_m(double delta_m) { bias_m_ += delta_m; }
  void set_drift_m_s(double drift_m_s) { drift_m_s_ = drift_m_s; }

 private:
  ClockParams p_;
  double bias_m_ = 0.0;
  double drift_m_s_ = 0.0;
};

/// A receiver clock with the behaviour of its class (receiver_class.hpp) over a ClockProcess:
///  - kFree: the ClockProcess alone;
///  - kMsJumps: after each step, |b| > 0.5 ms * c steps b by -sign(b) * 1 ms * c (the drift is
///    unchanged: u-blox receivers keep their time within 0.5 ms this way, RXM-RAWX clkReset);
///  - kSteered: after each step the frequency is set to -b / steering_tau_s, i.e. the receiver
///    removes its oscillator's drift (its own estimate taken as exact) and lets b decay.
class ReceiverClock {
 public:
  ReceiverClock(const ClockParams& p, ClockBehaviour behaviour, double steering_tau_s)
      : clock_(p), behaviour_(behaviour), steering_tau_s_(steering_tau_s) {
    if (behaviour_ == ClockBehaviour::kSteered) steer();
  }
  /// Advances by dt_s with two standard-normal samples; returns the jump applied to the
  /// offset in this step (m; 0 without one).
  double step(double dt_s, double w1, double w2);
  double bias_m() const { return clock_.bias_m(); }
  double drift_m_s() const { return clock_.drift_m_s(); }

 private:
  void steer() { clock_.set_drift_m_s(-clock_.bias_m() / steering_tau_s_); }
  ClockProcess clock_;
  ClockBehaviour behaviour_;
  double steering_tau_s_;
};

}  // namespace plnav::sim
