#include "plnav/plan/evaluator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "plnav/core/error.hpp"
#include "sym4.hpp"

namespace plnav::plan {
namespace {

/// Per-candidate buffers of at most this many doubles in total (64 MB) for the p95 statistic.
constexpr size_t kMaxBufferValues = size_t(8) << 20;

/// Row [-u^T, 1] from point p to transmitter x.
inline void row_to(const Eigen::Vector3d& x, const Eigen::Vector3d& p, double* g) {
  const Eigen::Vector3d d = x - p;
  const double inv = 1.0 / d.norm();
  g[0] = -d[0] * inv;
  g[1] = -d[1] * inv;
  g[2] = -d[2] * inv;
  g[3] = 1.0;
}

double nearest_rank_p95(std::vector<double>& v) {
  if (v.empty()) return 0.0;
  const size_t rank = static_cast<size_t>(std::ceil(0.95 * static_cast<double>(v.size())));
  const size_t i = std::min(v.size() - 1, rank == 0 ? 0 : rank - 1);
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(i), v.end());
  return v[i];
}

/// Sum and maximum over one point's samples [s0, s1) of the capped metric after adding row g
/// (1/w = inv_w), writing each value to out when out is not null. The metric is a template
/// argument so the inner loop has no switch; `base` holds each sample's traces of Q.
template <Metric M>
void point_kernel(const SampleState* from, const QTraces* base, size_t n, const double* g, double w,
                  double inv_w, const Eigen::Vector3d& up, double cap, double& sum, double& mx,
                  double* out) {
  for (size_t i = 0; i < n; ++i) {
    const SampleState& st = from[i];
    double v = cap;
    if (st.solvable) [[likely]] {
      const double* q = st.m;
      double a[4];
      sym_times(q, g, a);
      const double inv = 1.0 / (inv_w + g[0] * a[0] + g[1] * a[1] + g[2] * a[2] + g[3] * a[3]);
      double t;
      if constexpr (M == Metric::kPdop || M == Metric::kSigma3d) {
        t = base[i].pos - (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]) * inv;
      } else if constexpr (M == Metric::kGdop) {
        t = base[i].all - (a[0] * a[0] + a[1] * a[1] + a[2] * a[2] + a[3] * a[3]) * inv;
      } else {
        const double ua = up[0] * a[0] + up[1] * a[1] + up[2] * a[2];
        const double vu = base[i].up - ua * ua * inv;
        t = M == Metric::kVdop ? vu
                               : base[i].pos - (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]) * inv - vu;
      }
      v = std::min(std::sqrt(std::max(t, 0.0)), cap);
    } else {
      QTraces tr;
      if (traces_after_row(st, g, w, up, tr)) v = std::min(metric_value(tr, M), cap);
    }
    sum += v;
    mx = std::max(mx, v);
    if (out) out[i] = v;
  }
}

using Kernel = void (*)(const SampleState*, const QTraces*, size_t, const double*, double, double,
                        const Eigen::Vector3d&, double, double&, double&, double*);

Kernel kernel_for(Metric m) {
  switch (m) {
    case Metric::kPdop:
      return &point_kernel<Metric::kPdop>;
    case Metric::kHdop:
      return &point_kernel<Metric::kHdop>;
    case Metric::kVdop:
      return &point_kernel<Metric::kVdop>;
    case Metric::kGdop:
      return &point_kernel<Metric::kGdop>;
    case Metric::kSigma3d:
      return &point_kernel<Metric::kSigma3d>;
  }
  return &point_kernel<Metric::kPdop>;
}

}  // namespace

const char* to_string(Metric m) {
  switch (m) {
    case Metric::kPdop:
      return "pdop";
    case Metric::kHdop:
      return "hdop";
    case Metric::kVdop:
      return "vdop";
    case Metric::kGdop:
      return "gdop";
    case Metric::kSigma3d:
      return "sigma3d_m";
  }
  return "?";
}

const char* to_string(Statistic s) {
  switch (s) {
    case Statistic::kMean:
      return "mean";
    case Statistic::kP95:
      return "p95";
    case Statistic::kMax:
      return "max";
  }
  return "?";
}

const char* metric_unit(Metric m) {
  return m == Metric::kSigma3d ? "m" : "unitless";
}

double metric_value(const QTraces& t, Metric m) {
  switch (m) {
    case Metric::kPdop:
    case Metric::kSigma3d:
      return std::sqrt(std::max(t.pos, 0.0));
    case Metric::kHdop:
      return std::sqrt(std::max(t.pos - t.up, 0.0));
    case Metric::kVdop:
      return std::sqrt(std::max(t.up, 0.0));
    case Metric::kGdop:
      return std::sqrt(std::max(t.all, 0.0));
  }
  return 0.0;
}

Evaluator::Evaluator(const Geometry& geometry, const std::vector<Transmitter>& candidates,
                     const Objective& objective, const GeometryOptions& options, int threads)
    : g_(geometry), cands_(candidates), obj_(objective), threads_(threads) {
  if ((objective.metric == Metric::kSigma3d) != geometry.weighted)
    throw InputError("plan: the geometry's weighting does not match the metric");
  for (const auto& c : candidates)
    weight_.push_back(pseudolite_weight(c, options));
}

double Evaluator::reduce(std::vector<double>& v) const {
  if (v.empty()) return 0.0;
  switch (obj_.statistic) {
    case Statistic::kMean: {
      double s = 0.0;
      for (double x : v)
        s += x;
      return s / static_cast<double>(v.size());
    }
    case Statistic::kMax:
      return *std::max_element(v.begin(), v.end());
    case Statistic::kP95:
      return nearest_rank_p95(v);
  }
  return 0.0;
}

State Evaluator::with(const State& from, const std::vector<int>& add) const {
  State out = from;
  parallel_chunks(g_.n_points(), threads_, g_.point_begin, [&](size_t b, size_t e, int) {
    double row[4];
    for (size_t p = b; p < e; ++p) {
      for (int c : add) {
        row_to(cands_[size_t(c)].ecef_m, g_.points_ecef_m[p], row);
        for (size_t s = g_.point_begin[p]; s < g_.point_begin[p + 1]; ++s)
          add_row(out[s], row, weight_[size_t(c)]);
      }
    }
  });
  return out;
}

std::vector<double> Evaluator::objective_with_each(const State& from,
                                                   const std::vector<int>& cands) const {
  const size_t ns = g_.n_samples(), nc = cands.size();
  std::vector<double> result(nc, 0.0);
  if (ns == 0 || nc == 0) return result;
  const bool p95 = obj_.statistic == Statistic::kP95;
  const size_t batch = p95 ? std::max<size_t>(1, kMaxBufferValues / ns) : nc;
  const int nt = std::max(1, std::min<int>(resolve_threads(threads_), int(g_.n_points())));
  std::vector<double> buffer;
  // Traces of each sample's Q, the same for every candidate.
  std::vector<QTraces> base(ns);
  parallel_chunks(g_.n_points(), nt, g_.point_begin, [&](size_t b, size_t e, int) {
    for (size_t p = b; p < e; ++p)
      for (size_t i = g_.point_begin[p]; i < g_.point_begin[p + 1]; ++i)
        if (from[i].solvable) base[i] = traces(from[i], g_.up_ecef[p]);
  });
  const Kernel kernel = kernel_for(obj_.metric);
  for (size_t c0 = 0; c0 < nc; c0 += batch) {
    const size_t nb = std::min(batch, nc - c0);
    // Per thread partial sums and maxima, reduced in thread order (deterministic).
    std::vector<double> sum(size_t(nt) * nb, 0.0), mx(size_t(nt) * nb, 0.0);
    if (p95) buffer.assign(nb * ns, 0.0);
    parallel_chunks(g_.n_points(), nt, g_.point_begin, [&](size_t b, size_t e, int t) {
      double row[4];
      double* ts = &sum[size_t(t) * nb];
      double* tm = &mx[size_t(t) * nb];
      for (size_t p = b; p < e; ++p) {
        const size_t s0 = g_.point_begin[p], n = g_.point_begin[p + 1] - s0;
        for (size_t ci = 0; ci < nb; ++ci) {
          const size_t c = size_t(cands[c0 + ci]);
          row_to(cands_[c].ecef_m, g_.points_ecef_m[p], row);
          kernel(&from[s0], &base[s0], n, row, weight_[c], 1.0 / weight_[c], g_.up_ecef[p],
                 obj_.unsolvable_value, ts[ci], tm[ci], p95 ? &buffer[ci * ns + s0] : nullptr);
        }
      }
    });
    for (size_t ci = 0; ci < nb; ++ci) {
      double s = 0.0, m = 0.0;
      for (int t = 0; t < nt; ++t) {
        s += sum[size_t(t) * nb + ci];
        m = std::max(m, mx[size_t(t) * nb + ci]);
      }
      double& r = result[c0 + ci];
      if (obj_.statistic == Statistic::kMean) r = s / static_cast<double>(ns);
      if (obj_.statistic == Statistic::kMax) r = m;
      if (p95) {
        std::vector<double> v(buffer.begin() + std::ptrdiff_t(ci * ns),
                              buffer.begin() + std::ptrdiff_t((ci + 1) * ns));
        r = nearest_rank_p95(v);
      }
    }
  }
  evaluations_ += static_cast<long>(ns * nc);
  return result;
}

std::vector<double> Evaluator::sample_metric(const State& s) const {
  std::vector<double> v(s.size(), std::numeric_limits<double>::quiet_NaN());
  for (size_t p = 0; p < g_.n_points(); ++p) {
    for (size_t i = g_.point_begin[p]; i < g_.point_begin[p + 1]; ++i) {
      if (s[i].solvable) v[i] = metric_value(traces(s[i], g_.up_ecef[p]), obj_.metric);
    }
  }
  return v;
}

SetStats Evaluator::stats(const State& s) const {
  SetStats st;
  st.n_samples = s.size();
  if (s.empty()) return st;
  const std::vector<double> metric = sample_metric(s);
  std::vector<double> v(s.size());
  size_t unsolvable = 0, lt4 = 0;
  for (size_t i = 0; i < s.size(); ++i) {
    const bool ok = s[i].solvable != 0;
    v[i] = ok ? std::min(metric[i], obj_.unsolvable_value) : obj_.unsolvable_value;
    unsolvable += ok ? 0 : 1;
    lt4 += s[i].n_signals < 4 ? 1 : 0;
  }
  double sum = 0.0;
  for (double x : v)
    sum += x;
  st.mean = sum / static_cast<double>(v.size());
  st.max = *std::max_element(v.begin(), v.end());
  std::vector<double> copy = v;
  st.p95 = nearest_rank_p95(copy);
  st.objective = obj_.statistic == Statistic::kMean  ? st.mean
                 : obj_.statistic == Statistic::kMax ? st.max
                                                     : st.p95;
  st.unsolvable_share = double(unsolvable) / double(s.size());
  st.lt4_share = double(lt4) / double(s.size());
  return st;
}

std::vector<PointStats> Evaluator::point_stats(const State& s) const {
  std::vector<PointStats> out(g_.n_points());
  const double cap = obj_.unsolvable_value;
  // Capped values of the objective's metric (v) and of each DOP quantity (d[m]).
  std::vector<double> v, d[kPointMetrics];
  for (size_t p = 0; p < g_.n_points(); ++p) {
    v.clear();
    for (auto& x : d)
      x.clear();
    size_t unsolvable = 0, lt4 = 0;
    for (size_t i = g_.point_begin[p]; i < g_.point_begin[p + 1]; ++i) {
      const bool ok = s[i].solvable != 0;
      QTraces tr;
      if (ok) tr = traces(s[i], g_.up_ecef[p]);
      v.push_back(ok ? std::min(metric_value(tr, obj_.metric), cap) : cap);
      for (int m = 0; m < kPointMetrics; ++m)
        d[m].push_back(ok ? std::min(metric_value(tr, Metric(m)), cap) : cap);
      unsolvable += ok ? 0 : 1;
      lt4 += s[i].n_signals < 4 ? 1 : 0;
    }
    const double n = std::max<double>(1.0, double(v.size()));
    PointStats& o = out[p];
    o.value = reduce(v);
    for (int m = 0; m < kPointMetrics; ++m) {
      double sum = 0.0;
      for (double x : d[m])
        sum += x;
      o.mean[m] = sum / n;
      o.stat[m] = reduce(d[m]);
    }
    o.unsolvable_share = double(unsolvable) / n;
    o.lt4_share = double(lt4) / n;
  }
  return out;
}

}  // namespace plnav::plan
