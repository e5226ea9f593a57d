// Batch smoother: one Ceres problem over all nodes. The IMU chain (nodes, preintegration,
// prior, IMU and bias factors) is shared with the tightly coupled smoother (batch_tight.cpp).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <iomanip>
#include <sstream>
#include <thread>

#include <ceres/ceres.h>

#include "../band/batch_band.hpp"
#include "../graph/graph.hpp"
#include "plnav/core/constants.hpp"
#include "plnav/core/error.hpp"
#include "plnav/core/geodesy.hpp"
#include "plnav/core/limits.hpp"

namespace plnav::fgo {

using detail::StateBlocks;

Eigen::Vector3d antenna_position(const NavState& s, const Eigen::Vector3d& lever) {
  return s.p_ecef_m + s.q_eb.toRotationMatrix() * lever;
}

void FgoOptions::validate() const {
  auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw InputError(std::string("fuse: ") + name + " must be a finite number > 0 (got " +
                       std::to_string(v) + ")");
  };
  positive(noise.gyro_noise_rad_s_sqrt_hz, "gyro noise density");
  positive(noise.accel_noise_m_s2_sqrt_hz, "accel noise density");
  positive(noise.gyro_bias_rw_rad_s2_sqrt_hz, "gyro bias random walk");
  positive(noise.accel_bias_rw_m_s3_sqrt_hz, "accel bias random walk");
  positive(prior.position_m, "prior position sigma");
  positive(prior.velocity_m_s, "prior velocity sigma");
  positive(prior.roll_pitch_rad, "prior roll/pitch sigma");
  positive(prior.yaw_rad, "prior yaw sigma");
  positive(prior.gyro_bias_rad_s, "prior gyro bias sigma");
  positive(prior.accel_bias_m_s2, "prior accel bias sigma");
  positive(loss_scale, "loss scale");
  positive(velocity_loss_scale, "velocity loss scale");
  positive(gate_accel_sigma_m_s2, "gate acceleration sigma");
  if (!(gate_sigma >= 0.0) || !std::isfinite(gate_sigma))
    throw InputError("fuse: gate sigma must be a finite number >= 0 (0: no gate)");
  positive(position_cov_scale, "position covariance scale");
  positive(max_node_interval_s, "max node interval");
  positive(max_imu_gap_s, "max IMU gap");
  positive(max_imu_gap_error_s, "max IMU gap (error)");
  positive(function_tolerance, "function tolerance");
  positive(window_function_tolerance, "window function tolerance");
  positive(gradient_tolerance, "gradient tolerance");
  positive(parameter_tolerance, "parameter tolerance");
  positive(initial_trust_region_radius, "initial trust region radius");
  // Upper limits (limits.hpp): beyond them a value is a unit or typing error, and it would
  // make the normal equations meaningless.
  auto at_most = [](double v, double max, const char* name, const char* unit) {
    if (!(v <= max))
      throw InputError(std::string("fuse: ") + name + " " + std::to_string(v) + " " + unit +
                       " is above the limit " + std::to_string(max) + " " + unit + " (limits.hpp)");
  };
  at_most(noise.gyro_noise_rad_s_sqrt_hz, limits::kMaxNoiseDensity, "gyro noise density",
          "rad/s/sqrt(Hz)");
  at_most(noise.accel_noise_m_s2_sqrt_hz, limits::kMaxNoiseDensity, "accel noise density",
          "m/s^2/sqrt(Hz)");
  at_most(noise.gyro_bias_rw_rad_s2_sqrt_hz, limits::kMaxNoiseDensity, "gyro bias random walk",
          "rad/s^2/sqrt(Hz)");
  at_most(noise.accel_bias_rw_m_s3_sqrt_hz, limits::kMaxNoiseDensity, "accel bias random walk",
          "m/s^3/sqrt(Hz)");
  at_most(prior.position_m, limits::kMaxPositionSigma_m, "prior position sigma", "m");
  at_most(prior.velocity_m_s, limits::kMaxSpeed_m_s, "prior velocity sigma", "m/s");
  at_most(prior.roll_pitch_rad, kPi, "prior roll/pitch sigma", "rad");
  at_most(prior.yaw_rad, 2.0 * kPi, "prior yaw sigma", "rad");
  at_most(prior.gyro_bias_rad_s, limits::kMaxGyro_rad_s, "prior gyro bias sigma", "rad/s");
  at_most(prior.accel_bias_m_s2, limits::kMaxAccel_m_s2, "prior accel bias sigma", "m/s^2");
  at_most(position_cov_scale, 1e6, "position covariance scale", "");
  at_most(max_node_interval_s, limits::kMaxDuration_s, "max node interval", "s");
  if (max_node_interval_s < limits::kMinNodeInterval_s)
    throw InputError("fuse: max node interval " + std::to_string(max_node_interval_s) +
                     " s is below the limit " + std::to_string(limits::kMinNodeInterval_s) +
                     " s (limits.hpp)");
  if (!lever_arm_frd_m.allFinite()) throw InputError("fuse: lever arm is not finite");
  if (lever_arm_frd_m.cwiseAbs().maxCoeff() > limits::kMaxLeverArm_m)
    throw InputError(
        "fuse: lever arm component " + std::to_string(lever_arm_frd_m.cwiseAbs().maxCoeff()) +
        " m is above the limit " + std::to_string(limits::kMaxLeverArm_m) + " m (limits.hpp)");
  if (max_iterations < 1) throw InputError("fuse: max_iterations must be >= 1");
  if (!(warm_start_chunk_s >= 0.0) || !(warm_start_chunk_s <= limits::kMaxDuration_s))
    throw InputError("fuse: warm_start_chunk_s must be in [0, " +
                     std::to_string(limits::kMaxDuration_s) + "] s (0: off)");
  if (warm_start_max_iterations < 1)
    throw InputError("fuse: warm_start_max_iterations must be >= 1");
  if (window_nodes < 2) throw InputError("fuse: window length must be >= 2 nodes");
  if (window_iterations < 1) throw InputError("fuse: window_iterations must be >= 1");
  if (num_threads < 1) throw InputError("fuse: num_threads must be >= 1");
  if (build_threads < 0 || build_threads > kMaxBuildThreads)
    throw InputError("fuse: build_threads must be in [0, " + std::to_string(kMaxBuildThreads) +
                     "] (0: the hardware's)");
}

namespace detail {

namespace {

/// Threads of the batch build: opt.build_threads (0 = the hardware's), at most one per 64
/// intervals (below that a thread costs more than it saves).
int build_thread_count(const FgoOptions& opt, size_t intervals) {
  int t = opt.build_threads > 0 ? opt.build_threads
                                : static_cast<int>(std::thread::hardware_concurrency());
  t = std::max(t, 1);
  return static_cast<int>(
      std::min<size_t>(static_cast<size_t>(t), std::max<size_t>(1, intervals / 64)));
}

/// Runs fn(begin, end) over [0, n) split into `threads` contiguous chunks, one per thread (the
/// calling thread takes the first). An exception in a chunk is rethrown here after all joined.
template <typename Fn>
void parallel_chunks(size_t n, int threads, const Fn& fn) {
  if (threads <= 1 || n == 0) {
    fn(0, n);
    return;
  }
  std::vector<std::exception_ptr> errors(static_cast<size_t>(threads));
  auto run = [&](int i) {
    const size_t begin = n * static_cast<size_t>(i) / static_cast<size_t>(threads);
    const size_t end = n * static_cast<size_t>(i + 1) / static_cast<size_t>(threads);
    try {
      fn(begin, end);
    } catch (...) {
      errors[static_cast<size_t>(i)] = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  for (int i = 1; i < threads; ++i)
    pool.emplace_back(run, i);
  run(0);
  for (std::thread& th : pool)
    th.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace

BatchChain preintegrate_chain(const std::vector<ImuSample>& imu, const std::vector<double>& times,
                              const NavState& init, const FgoOptions& opt, SmootherReport& report) {
  BatchChain c;
  c.nodes = make_nodes(imu, times, opt, report);
  const size_t n = c.nodes.size();
  // Preintegrate between nodes about the initial bias; the initial state is propagated to the
  // first node when it refers to an earlier time.
  ImuCursor cursor(imu);
  c.x0 = state_at_first_node(init, c.nodes[0].t_s, cursor, imu, opt);
  c.pre.resize(n - 1);
  const int threads = build_thread_count(opt, n - 1);
  // Each chunk of consecutive intervals gets its own cursor; an interval's preintegration
  // depends only on its samples, so the result does not depend on the split.
  parallel_chunks(n - 1, threads, [&](size_t begin, size_t end) {
    ImuCursor chunk_cursor(imu);
    for (size_t k = begin; k < end; ++k)
      c.pre[k] = chunk_cursor.integrate(c.nodes[k].t_s, c.nodes[k + 1].t_s, c.x0.bg_rad_s,
                                        c.x0.ba_m_s2, opt.noise, opt.keep_imu_samples);
  });
  return c;
}

void complete_chain(BatchChain& c, const std::vector<Anchor>& anchors, const FgoOptions& opt,
                    ceres::Problem& problem, PoseManifold& manifold) {
  const size_t n = c.nodes.size();
  const int threads = build_thread_count(opt, n - 1);
  if (anchors[c.nodes[0].fix].valid)
    check_init_offset(c.x0, anchors[c.nodes[0].fix].p_ant_ecef_m, opt);
  c.x_init = initial_values(c.nodes, anchors, c.pre, c.x0, opt, &c.anchored);
  c.origin_ecef_m = c.x0.p_ecef_m;
  // The IMU factors (normal gravity at the initial p_i, square-root information of the
  // increment covariance) in parallel too; the problem is filled serially below.
  std::vector<std::unique_ptr<ImuFactor>> imu_factors(n - 1);
  parallel_chunks(n - 1, threads, [&](size_t begin, size_t end) {
    for (size_t k = begin; k < end; ++k)
      imu_factors[k] = make_imu_factor(c.pre[k], c.x_init[k], opt);
  });

  c.blocks.resize(n);
  for (size_t k = 0; k < n; ++k) {
    c.blocks[k] = blocks_from_state(c.x_init[k], c.origin_ecef_m);
    problem.AddParameterBlock(c.blocks[k].pose, 7, &manifold);
    problem.AddParameterBlock(c.blocks[k].motion, 9);
  }
  problem.AddResidualBlock(make_prior_factor(c.x0, opt, c.origin_ecef_m).release(), nullptr,
                           c.blocks[0].pose, c.blocks[0].motion);
  for (size_t k = 0; k + 1 < n; ++k) {
    problem.AddResidualBlock(imu_factors[k].release(), nullptr, c.blocks[k].pose,
                             c.blocks[k].motion, c.blocks[k + 1].pose, c.blocks[k + 1].motion);
    problem.AddResidualBlock(make_bias_factor(c.pre[k]->dt_s(), opt).release(), nullptr,
                             c.blocks[k].motion, c.blocks[k + 1].motion);
  }
}

BatchChain build_batch_chain(const std::vector<ImuSample>& imu, const std::vector<double>& times,
                             const std::vector<Anchor>& anchors, const NavState& init,
                             const FgoOptions& opt, SmootherReport& report, ceres::Problem& problem,
                             PoseManifold& manifold) {
  BatchChain c = preintegrate_chain(imu, times, init, opt, report);
  complete_chain(c, anchors, opt, problem, manifold);
  return c;
}

std::unordered_map<const double*, int> node_of_blocks(const BatchChain& c,
                                                      const NodeExtraBlocks& extras) {
  std::unordered_map<const double*, int> m;
  m.reserve(4 * c.blocks.size());
  for (size_t k = 0; k < c.blocks.size(); ++k) {
    m[c.blocks[k].pose] = static_cast<int>(k);
    m[c.blocks[k].motion] = static_cast<int>(k);
  }
  for (size_t k = 0; k < extras.size() && k < c.blocks.size(); ++k)
    for (const double* p : extras[k])
      m[p] = static_cast<int>(k);
  return m;
}

bool band_solve(ceres::Problem& problem, const std::vector<ceres::ResidualBlockId>& ids,
                const std::unordered_map<const double*, int>& node_of, int first, int end,
                const FgoOptions& opt, const ceres::Solver::Options& so,
                ceres::Solver::Summary* summary, bool globals) {
  if (!opt.batch_band_solver || opt.batch_linear_solver != ceres::SPARSE_NORMAL_CHOLESKY)
    return false;
  BandLm lm;
  if (!lm.build(problem, ids, node_of, first, end, globals)) return false;
  lm.solve(so, summary);
  return true;
}

void solve_batch(ceres::Problem& problem, const BatchChain& c, const FgoOptions& opt,
                 std::chrono::steady_clock::time_point t_start, SmootherResult& res,
                 const NodeExtraBlocks& extras) {
  const ceres::Solver::Options so = solver_options(opt, false);
  ceres::Solver::Summary summary;
  const auto t_solve = std::chrono::steady_clock::now();
  std::vector<ceres::ResidualBlockId> ids;
  problem.GetResidualBlocks(&ids);
  if (!band_solve(problem, ids, node_of_blocks(c, extras), 0, static_cast<int>(c.nodes.size()), opt,
                  so, &summary))
    ceres::Solve(so, &problem, &summary);
  // A warm start (run before this call) is part of the solve, not of the build.
  res.report.build_s =
      std::chrono::duration<double>(t_solve - t_start).count() - res.report.warm_start_s;
  res.report.solve_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_solve).count() +
      res.report.warm_start_s;
  res.report.iterations = static_cast<int>(summary.iterations.size()) - 1;
  res.report.final_cost = summary.final_cost;
  res.report.solver_summary = summary.BriefReport();
  if (!summary.IsSolutionUsable())
    throw std::runtime_error("fuse: the batch solve failed: " + summary.message);
  for (size_t k = 0; k < c.nodes.size(); ++k) {
    res.states.push_back(state_from_blocks(c.blocks[k], c.nodes[k].t_s, c.origin_ecef_m));
    res.has_position.push_back(c.nodes[k].fix >= 0);
  }
  trust_checks(summary, opt, res);
}

void trust_checks(const ceres::Solver::Summary& summary, const FgoOptions& opt,
                  SmootherResult& res) {
  SmootherReport& rep = res.report;
  auto warn = [&](const std::string& w) {
    rep.warnings.push_back("not trustworthy: " + w);
    ++rep.trust_warnings;
  };
  if (summary.termination_type == ceres::NO_CONVERGENCE)
    warn("the solver stopped at its iteration cap (" + std::to_string(rep.iterations) +
         " iterations, solver.max_iterations) before converging: " + summary.message);
  // Normalised chi-square of all residuals (position/measurement, IMU, bias, prior): each is
  // whitened, so 2 * cost / (residuals - parameters) is ~1 when the stated noise is right.
  const int dof = summary.num_residuals_reduced - summary.num_effective_parameters_reduced;
  if (dof > 0) {
    const double chi2 = 2.0 * summary.final_cost / dof;
    if (chi2 > kMaxNormalisedChi2) {
      std::ostringstream os;
      os.precision(3);
      os << "final cost is " << chi2 << " times its expectation (normalised chi-square, limit "
         << kMaxNormalisedChi2
         << "): the stated sigmas are too small or the data has outliers (positions.sigma_*, "
            "solver.position_cov_scale, imu noise)";
      warn(os.str());
    }
  }
  // Heading: observable only from horizontal motion (no magnetometer).
  double moved_m = 0.0;
  if (!res.states.empty()) {
    const Eigen::Matrix3d R = rot_enu_from_ecef(llh_from_ecef(res.states.front().p_ecef_m));
    for (const NavState& s : res.states)
      moved_m =
          std::max(moved_m, (R * (s.p_ecef_m - res.states.front().p_ecef_m)).head<2>().norm());
  }
  // The same distance the initialisation takes a heading from (init.min_displacement_m): an
  // indoor run that sets it to 0.5 m is not flagged for never moving 5 m.
  if (moved_m < opt.heading_min_motion_m) {
    std::ostringstream os;
    os << "heading not observable: the trajectory never moves " << opt.heading_min_motion_m
       << " m horizontally from its start (init.min_displacement_m; largest "
       << std::setprecision(3) << moved_m << " m); the heading is the initial one";
    warn(os.str());
  }
}

void batch_covariance(ceres::Problem& problem, const BatchChain& c, const FgoOptions& opt,
                      SmootherResult& res, const NodeExtraBlocks* extras,
                      const std::vector<Eigen::Matrix<double, 6, 6>>* pose_cov) {
  std::vector<Eigen::Matrix<double, 6, 6>> band;
  const std::vector<Eigen::Matrix<double, 6, 6>>* poses =
      pose_cov && pose_cov->size() == c.blocks.size() ? pose_cov : nullptr;
  if (!poses && extras && band_pose_covariances(problem, c, *extras, band)) poses = &band;
  if (poses) {
    for (size_t k = 0; k < c.blocks.size(); ++k) {
      const Eigen::Matrix3d C_enu =
          antenna_cov_enu(res.states[k], (*poses)[k], opt.lever_arm_frd_m);
      res.p_ant_cov_enu_m2.push_back(C_enu);
      res.p_ant_std_enu_m.push_back(C_enu.diagonal().cwiseMax(0.0).cwiseSqrt());
    }
    return;
  }
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::SPARSE_QR;
  co.num_threads = opt.num_threads;
  ceres::Covariance cov(co);
  std::vector<std::pair<const double*, const double*>> pairs;
  for (const StateBlocks& b : c.blocks)
    pairs.emplace_back(b.pose, b.pose);
  if (!cov.Compute(pairs, &problem)) {
    res.report.warnings.push_back("position std not available: covariance computation failed");
    return;
  }
  for (size_t k = 0; k < c.blocks.size(); ++k) {
    Eigen::Matrix<double, 6, 6, Eigen::RowMajor> C;
    cov.GetCovarianceBlockInTangentSpace(c.blocks[k].pose, c.blocks[k].pose, C.data());
    const Eigen::Matrix3d C_enu = antenna_cov_enu(res.states[k], C, opt.lever_arm_frd_m);
    res.p_ant_cov_enu_m2.push_back(C_enu);
    res.p_ant_std_enu_m.push_back(C_enu.diagonal().cwiseMax(0.0).cwiseSqrt());
  }
}

}  // namespace detail

SmootherResult run_batch(const std::vector<ImuSample>& imu, const std::vector<PositionFix>& fixes,
                         const NavState& init, const FgoOptions& opt) {
  SmootherResult res;
  const auto t_start = std::chrono::steady_clock::now();
  detail::validate_inputs(imu, fixes, opt, res.report);

  ceres::Problem problem(detail::chain_problem_options());  // takes the cost functions
  PoseManifold manifold;
  // Gross outliers neither start the solver nor get a factor (their nodes stay, IMU-bridged).
  // The gate predicts with the chain's own preintegrations (no second pass over the IMU).
  detail::BatchChain c =
      detail::preintegrate_chain(imu, detail::fix_times(fixes), init, opt, res.report);
  const std::vector<bool> rejected = detail::gate_fixes(c, fixes, opt, res.report);
  std::vector<detail::Anchor> anchors = detail::anchors_of(fixes);
  for (size_t k = 0; k < fixes.size(); ++k)
    if (rejected[k]) anchors[k].valid = false;
  detail::complete_chain(c, anchors, opt, problem, manifold);
  const std::unique_ptr<ceres::LossFunction> loss = detail::make_loss(opt);
  const std::unique_ptr<ceres::LossFunction> velocity_loss =
      detail::make_loss(opt.velocity_loss, opt.velocity_loss_scale);
  detail::ImuCursor cursor(imu);
  for (size_t k = 0; k < c.nodes.size(); ++k) {
    if (c.nodes[k].fix < 0 || rejected[c.nodes[k].fix]) continue;
    problem.AddResidualBlock(
        detail::make_position_factor(fixes[c.nodes[k].fix], opt, c.origin_ecef_m).release(),
        loss.get(), c.blocks[k].pose);
    const PositionFix& f = fixes[c.nodes[k].fix];
    if (!f.has_velocity) continue;
    // The body rate at the epoch as the TC range-rate factors take it (batch_tight.cpp).
    const Eigen::Vector3d omega_b = cursor.at(c.nodes[k].t_s).gyro_rad_s - c.x0.bg_rad_s;
    problem.AddResidualBlock(detail::make_velocity_factor(f, opt, omega_b).release(),
                             velocity_loss.get(), c.blocks[k].pose, c.blocks[k].motion);
    ++res.report.velocities_used;
  }
  detail::warm_start(problem, c, opt, res.report);
  detail::solve_batch(problem, c, opt, t_start, res);
  for (size_t k = 0; k < c.nodes.size(); ++k)
    if (c.nodes[k].fix >= 0 && rejected[c.nodes[k].fix]) res.has_position[k] = false;
  if (opt.compute_covariance) detail::batch_covariance(problem, c, opt, res);
  return res;
}

std::vector<NavState> propagate_to_times(const std::vector<ImuSample>& imu,
                                         const std::vector<NavState>& states,
                                         const std::vector<double>& times_s,
                                         const FgoOptions& opt) {
  std::vector<NavState> out;
  if (states.empty() || imu.size() < 2) return out;
  detail::ImuCursor cursor(imu);
  size_t node = 0;
  for (double t : times_s) {
    if (t < states.front().t_s || t > states.back().t_s) continue;
    while (node + 1 < states.size() && states[node + 1].t_s <= t)
      ++node;
    const NavState& s = states[node];
    if (t - s.t_s < 1e-9) {
      out.push_back(s);
      continue;
    }
    auto p = cursor.integrate(s.t_s, t, s.bg_rad_s, s.ba_m_s2, opt.noise, false, false);
    out.push_back(detail::predict(s, *p, opt, t));
  }
  return out;
}

std::vector<NavState> propagate_imu_rate(const std::vector<ImuSample>& imu,
                                         const std::vector<NavState>& states,
                                         const FgoOptions& opt) {
  std::vector<double> times;
  for (const ImuSample& s : imu)
    times.push_back(s.t_s);
  return propagate_to_times(imu, states, times, opt);
}

}  // namespace plnav::fgo
