#include "plnav/eval/interpolate.hpp"

#include <algorithm>

namespace plnav {

namespace {

Eigen::Vector3d hermite(const TrajectoryPoint& a, const TrajectoryPoint& b, double s, double dt) {
  // Cubic Hermite basis on s in [0, 1]; tangents are velocities scaled by the interval.
  const double s2 = s * s, s3 = s2 * s;
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s;
  const double h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
  return h00 * a.p_ecef_m + h10 * dt * a.v_ecef_m_s + h01 * b.p_ecef_m + h11 * dt * b.v_ecef_m_s;
}

}  // namespace

std::optional<Eigen::Vector3d> interpolate_position(const std::vector<TrajectoryPoint>& ref,
                                                    const GpsTime& t, const InterpOptions& opt) {
  if (ref.empty()) return std::nullopt;
  const double tol = std::max(0.0, opt.edge_tolerance_s);
  if (t - ref.front().time < -tol || t - ref.back().time > tol) return std::nullopt;
  if (ref.size() == 1) return ref.front().p_ecef_m;
  // First reference point later than t; the bracket is [it-1, it].
  auto it = std::upper_bound(ref.begin(), ref.end(), t,
                             [](const GpsTime& x, const TrajectoryPoint& p) { return x < p.time; });
  if (it == ref.begin()) return ref.front().p_ecef_m;  // within tolerance before the start
  if (it == ref.end()) return ref.back().p_ecef_m;     // at or within tolerance after the end
  const TrajectoryPoint& a = *(it - 1);
  const TrajectoryPoint& b = *it;
  const double dt = b.time - a.time;
  const double s = (t - a.time) / dt;
  if (s == 0.0) return a.p_ecef_m;
  if (opt.max_gap_s > 0.0 && dt > opt.max_gap_s) return std::nullopt;
  const bool vel = a.has_velocity && b.has_velocity;
  if (opt.method != InterpMethod::kLinear && vel) return hermite(a, b, s, dt);
  return (1.0 - s) * a.p_ecef_m + s * b.p_ecef_m;
}

std::optional<Eigen::Vector3d> interpolate_velocity(const std::vector<TrajectoryPoint>& ref,
                                                    const GpsTime& t, const InterpOptions& opt) {
  if (ref.empty()) return std::nullopt;
  const double tol = std::max(0.0, opt.edge_tolerance_s);
  if (t - ref.front().time < -tol || t - ref.back().time > tol) return std::nullopt;
  auto v_of = [](const TrajectoryPoint& p) -> std::optional<Eigen::Vector3d> {
    if (!p.has_velocity) return std::nullopt;
    return p.v_ecef_m_s;
  };
  auto it = std::upper_bound(ref.begin(), ref.end(), t,
                             [](const GpsTime& x, const TrajectoryPoint& p) { return x < p.time; });
  if (it == ref.begin()) return v_of(ref.front());
  if (it == ref.end()) return v_of(ref.back());
  const TrajectoryPoint& a = *(it - 1);
  const TrajectoryPoint& b = *it;
  const double dt = b.time - a.time;
  const double s = (t - a.time) / dt;
  if (s == 0.0) return v_of(a);
  if (opt.max_gap_s > 0.0 && dt > opt.max_gap_s) return std::nullopt;
  if (!a.has_velocity || !b.has_velocity) return std::nullopt;
  return (1.0 - s) * a.v_ecef_m_s + s * b.v_ecef_m_s;
}

}  // namespace plnav
