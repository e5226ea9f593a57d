#pragma once
/// @file evaluator.hpp
/// The planner's objective: a DOP (or the predicted LS 3D sigma) per (point, epoch) sample with
/// a set of candidate pseudolites added to the base geometry, reduced over all samples by a
/// statistic. Adding a pseudolite is a rank-one (Sherman-Morrison) update of Q = N^-1, so a
/// candidate costs ~40 floating-point operations per sample; threads split the points.

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "plnav/plan/geometry.hpp"

namespace plnav::plan {

/// What is minimised per sample. DOPs are unitless (unit-weight rows, ENU at the point);
/// kSigma3d is the predicted single-difference LS 3D position sigma (m): sqrt(trace Q_pos) with
/// the LS weighting (GeometryOptions::weighted).
enum class Metric : uint8_t { kPdop, kHdop, kVdop, kGdop, kSigma3d };
/// How samples are reduced: mean, 95th percentile (nearest rank: the ceil(0.95 n)-th smallest),
/// or maximum.
enum class Statistic : uint8_t { kMean, kP95, kMax };

/// "pdop", "hdop", "vdop", "gdop", "sigma3d_m" / "mean", "p95", "max".
const char* to_string(Metric m);
const char* to_string(Statistic s);
/// Unit text for plots: "unitless" or "m".
const char* metric_unit(Metric m);

struct Objective {
  Metric metric = Metric::kPdop;
  Statistic statistic = Statistic::kMean;
  /// Value given to a sample without a solution (fewer than 4 signals or singular geometry), in
  /// the metric's unit; also the cap of every sample value (a near-singular geometry with PDOP
  /// 1e4 counts no worse than none).
  double unsolvable_value = 100.0;
};

/// The metric of Q's traces (NaN-free; negative round-off clamped to 0).
double metric_value(const struct QTraces& t, Metric m);

/// Statistics of one set over all samples.
struct SetStats {
  double objective = 0.0;                   ///< The objective's statistic of the capped values.
  double mean = 0.0, p95 = 0.0, max = 0.0;  ///< Of the capped values (metric unit).
  double unsolvable_share = 0.0;  ///< Samples without a solution (< 4 signals or singular).
  double lt4_share = 0.0;         ///< Samples with fewer than 4 signals.
  size_t n_samples = 0;
};

/// The DOP quantities written per point (grid.csv), in the order of Metric: PDOP, HDOP, VDOP,
/// GDOP. In a weighted geometry (metric sigma3d_m) the same traces of Q are the LS sigmas (m):
/// 3D, horizontal, vertical and 3D + clock.
inline constexpr int kPointMetrics = 4;

/// Per point over its epochs: the objective's statistic of the capped values, and the shares.
struct PointStats {
  double value = 0.0;
  double unsolvable_share = 0.0;
  double lt4_share = 0.0;
  /// Mean and the objective's statistic over the point's epochs of each DOP quantity, indexed
  /// by Metric (kPdop .. kGdop), capped and valued at unsolvable_value as the objective.
  double mean[kPointMetrics] = {0, 0, 0, 0};
  double stat[kPointMetrics] = {0, 0, 0, 0};
};

class Evaluator {
 public:
  /// geometry and candidates must outlive the evaluator. Candidates must lie > 0.1 m from
  /// every point (the planner's feasibility filter guarantees it).
  Evaluator(const Geometry& geometry, const std::vector<Transmitter>& candidates,
            const Objective& objective, const GeometryOptions& options, int threads = 0);

  /// `from` with the given candidates (indices into the candidates) added.
  State with(const State& from, const std::vector<int>& add) const;
  /// The objective of `from` plus candidate c, for each c in cands.
  std::vector<double> objective_with_each(const State& from, const std::vector<int>& cands) const;
  /// Full statistics of a state.
  SetStats stats(const State& s) const;
  /// Per-point statistics of a state.
  std::vector<PointStats> point_stats(const State& s) const;
  /// Uncapped metric per sample; NaN where unsolvable.
  std::vector<double> sample_metric(const State& s) const;

  const Geometry& geometry() const { return g_; }
  const std::vector<Transmitter>& candidates() const { return cands_; }
  const Objective& objective() const { return obj_; }
  /// Sample evaluations so far (one candidate set at one sample = 1).
  long evaluations() const { return evaluations_.load(); }

 private:
  double reduce(std::vector<double>& values) const;

  const Geometry& g_;
  const std::vector<Transmitter>& cands_;
  Objective obj_;
  std::vector<double> weight_;  ///< Per candidate row weight.
  int threads_;
  mutable std::atomic<long> evaluations_{0};
};

}  // namespace plnav::plan
