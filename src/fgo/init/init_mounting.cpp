// Mounting checks of the automatic initialisation: gravity must point up in the body frame, and
// in turns the lateral specific force must follow speed * yaw rate.
#include <algorithm>
#include <cmath>
#include <complex>
#include <sstream>

#include <Eigen/Geometry>

#include "init_detail.hpp"
#include "plnav/core/constants.hpp"
#include "plnav/core/error.hpp"
#include "plnav/core/geodesy.hpp"
#include "plnav/core/rotation.hpp"
#include "plnav/imu/imu_io.hpp"

namespace plnav::fgo::detail {

using Eigen::Matrix3d;
using Eigen::Vector3d;

ImuWindowStats imu_window_stats(const std::vector<ImuSample>& imu, double t0, double window) {
  ImuWindowStats st;
  Vector3d sa = Vector3d::Zero(), sa2 = Vector3d::Zero(), sg = Vector3d::Zero(),
           sg2 = Vector3d::Zero();
  for (const ImuSample& s : imu) {
    if (s.t_s < t0) continue;
    if (s.t_s > t0 + window) break;
    sa += s.accel_m_s2;
    sa2 += s.accel_m_s2.cwiseAbs2();
    sg += s.gyro_rad_s;
    sg2 += s.gyro_rad_s.cwiseAbs2();
    ++st.n;
  }
  if (st.n == 0) return st;
  st.mean_accel_m_s2 = sa / st.n;
  st.std_accel_m_s2 = (sa2 / st.n - st.mean_accel_m_s2.cwiseAbs2()).cwiseMax(0.0).cwiseSqrt();
  st.mean_gyro_rad_s = sg / st.n;
  st.std_gyro_rad_s = (sg2 / st.n - st.mean_gyro_rad_s.cwiseAbs2()).cwiseMax(0.0).cwiseSqrt();
  return st;
}

bool ImuWindowStats::quiet(const AutoInitOptions& opt) const {
  // A steady turn is quiet in variance but not at rest: the mean rate must be small as well.
  return n > 0 && std_accel_m_s2.maxCoeff() <= opt.standstill_accel_std_m_s2 &&
         std_gyro_rad_s.maxCoeff() <= opt.standstill_gyro_std_rad_s &&
         mean_gyro_rad_s.norm() <= opt.standstill_gyro_std_rad_s;
}

Vector3d rpy_deg_of_rotation(const Matrix3d& R) {
  Vector3d rpy = rpy_deg_from_rotation(R);
  for (int i = 0; i < 3; ++i)
    if (std::abs(rpy[i]) < 1e-9) rpy[i] = 0.0;  // no "-0"
  return rpy;
}

namespace {

std::string rpy_text(const Vector3d& rpy) {
  std::ostringstream os;
  os << "[" << std::lround(rpy.x()) << ", " << std::lround(rpy.y()) << ", " << std::lround(rpy.z())
     << "]";
  return os.str();
}

Matrix3d mounting(const AutoInitOptions& opt) {
  return rot_body_from_sensor(opt.mounting_rpy_deg.x(), opt.mounting_rpy_deg.y(),
                              opt.mounting_rpy_deg.z());
}

}  // namespace

void check_gravity_direction(const Vector3d& f, const AutoInitOptions& opt) {
  if (!(f.norm() > 1.0)) {
    std::ostringstream os;
    os << "fuse: the mean specific force over the first " << opt.static_window_s << " s is "
       << f.norm()
       << " m/s^2, far below gravity (9.8): check imu.accel units (g vs m/s^2) and columns";
    throw InputError(os.str());
  }
  const Vector3d u = f.normalized();
  const double tilt_deg = std::acos(std::clamp(-u.z(), -1.0, 1.0)) * kRadToDeg;
  if (tilt_deg <= opt.max_tilt_deg) return;
  // The axis-aligned correction (body axes relabelled) that brings f closest to -z.
  using Eigen::AngleAxisd;
  const Matrix3d cands[] = {Matrix3d::Identity(),
                            AngleAxisd(kPi, Vector3d::UnitX()).toRotationMatrix(),
                            AngleAxisd(0.5 * kPi, Vector3d::UnitX()).toRotationMatrix(),
                            AngleAxisd(-0.5 * kPi, Vector3d::UnitX()).toRotationMatrix(),
                            AngleAxisd(0.5 * kPi, Vector3d::UnitY()).toRotationMatrix(),
                            AngleAxisd(-0.5 * kPi, Vector3d::UnitY()).toRotationMatrix()};
  Matrix3d best = cands[0];
  for (const Matrix3d& c : cands)
    if ((c * u).z() < (best * u).z()) best = c;
  int axis = 0;
  u.cwiseAbs().maxCoeff(&axis);
  const char* names[] = {"x", "y", "z"};
  std::ostringstream os;
  os.precision(3);
  os << "fuse: IMU mounting: at the start the specific force in the FRD body frame is (" << f.x()
     << ", " << f.y() << ", " << f.z() << ") m/s^2, pointing " << (u[axis] > 0 ? "+" : "-")
     << names[axis] << ", " << tilt_deg << " deg from up (-z in FRD)";
  if (axis == 2 && u.z() > 0) os << ": the IMU is upside down";
  os << "; imu.mounting_rpy_deg: " << rpy_text(rpy_deg_of_rotation(best * mounting(opt)))
     << " fits (configured: " << rpy_text(opt.mounting_rpy_deg) << ")";
  throw InputError(os.str());
}

namespace {

/// The yaw mounting test looks at the first this much (s) of segments in motion (speed >=
/// kYawCheckMovingSpeed_m_s) ...
constexpr double kYawCheckSpan_s = 120.0;
constexpr double kYawCheckMovingSpeed_m_s = 0.2;
/// ... in segments of at least this length between fixes (s): speeds from fixes 1 s apart
/// (not from consecutive fixes of a 10-50 Hz local positioning system, whose speed noise would
/// drown the motion), no segment across a gap of more than kYawCheckMaxGap_s.
constexpr double kYawCheckSegment_s = 1.0;
constexpr double kYawCheckMaxGap_s = 2.0;
/// A channel counts when its slope magnitude is at least 0.3 (the regressor's noise attenuates
/// it below 1) and the combined yaw is known to 10 deg (1 sigma): then a yaw beyond 45 deg is a
/// 3.5 sigma event for a correctly mounted IMU.
constexpr double kYawCheckMinSlope = 0.3;
constexpr double kYawCheckMaxSigma_rad = 10.0 * kDegToRad;

using Complex = std::complex<double>;

/// Complex regression m = k * b (+ constant) of the horizontal specific force (x + iy, FRD) on
/// its prediction b: angle of k (the sensor's yaw is minus it), its 1-sigma standard error, and
/// whether the channel is informative.
struct ChannelFit {
  double angle_rad = 0.0, sigma_rad = kPi;
  bool ok = false;
};

ChannelFit fit_channel(const std::vector<Complex>& b, const std::vector<Complex>& m) {
  ChannelFit out;
  const size_t n = b.size();
  if (n < 4) return out;
  Complex mb = 0.0, mm = 0.0;
  for (size_t k = 0; k < n; ++k) {
    mb += b[k];
    mm += m[k];
  }
  mb /= static_cast<double>(n);
  mm /= static_cast<double>(n);
  double sbb = 0.0;
  Complex z = 0.0;
  for (size_t k = 0; k < n; ++k) {
    sbb += std::norm(b[k] - mb);
    z += (m[k] - mm) * std::conj(b[k] - mb);
  }
  if (!(sbb > 0.0)) return out;
  const Complex slope = z / sbb;
  double rss = 0.0;
  for (size_t k = 0; k < n; ++k)
    rss += std::norm((m[k] - mm) - slope * (b[k] - mb));
  const double sigma_m = std::sqrt(rss / (2.0 * static_cast<double>(n) - 4.0));
  out.angle_rad = std::arg(slope);
  out.sigma_rad = std::abs(slope) > 0.0 ? sigma_m / (std::abs(slope) * std::sqrt(sbb)) : kPi;
  out.ok = std::abs(slope) >= kYawCheckMinSlope && std::isfinite(out.sigma_rad);
  return out;
}

}  // namespace

void check_yaw_mounting(const std::vector<ImuSample>& imu, const std::vector<PositionFix>& fixes,
                        size_t f0, const AutoInitOptions& opt) {
  if (imu.size() < 2) return;
  // Segments of >= kYawCheckSegment_s between fixes: speed, mean rate and force (one pass, an
  // IMU cursor), until kYawCheckSpan_s of them were in motion: a run that starts with minutes
  // of static alignment (common indoors and in survey data sets) is checked once it moves.
  struct Segment {
    double t_mid, speed;
    Vector3d f, w;
    bool chained;  ///< follows the previous segment without a gap
  };
  std::vector<Segment> seg;
  size_t a = f0, i = 0;
  bool chained = false;
  double moving_s = 0.0;
  for (size_t k = f0 + 1;
       k < fixes.size() && fixes[k].t_s <= imu.back().t_s && moving_s < kYawCheckSpan_s; ++k) {
    if (fixes[k].t_s - fixes[k - 1].t_s > kYawCheckMaxGap_s) {
      a = k;
      chained = false;
      continue;
    }
    const double dt = fixes[k].t_s - fixes[a].t_s;
    if (dt < kYawCheckSegment_s) continue;
    Segment s;
    s.t_mid = 0.5 * (fixes[a].t_s + fixes[k].t_s);
    const Matrix3d R = rot_enu_from_ecef(llh_from_ecef(fixes[a].p_ant_ecef_m));
    s.speed = (R * (fixes[k].p_ant_ecef_m - fixes[a].p_ant_ecef_m)).head<2>().norm() / dt;
    s.chained = chained;
    s.f = s.w = Vector3d::Zero();
    int n = 0;
    while (i < imu.size() && imu[i].t_s < fixes[a].t_s)
      ++i;
    for (; i < imu.size() && imu[i].t_s <= fixes[k].t_s; ++i, ++n) {
      s.f += imu[i].accel_m_s2;
      s.w += imu[i].gyro_rad_s;
    }
    chained = n > 0;
    if (n > 0) {
      s.f /= n;
      s.w /= n;
      seg.push_back(s);
      if (s.speed >= kYawCheckMovingSpeed_m_s) moving_s += dt;
    }
    a = k;
  }
  // Lateral: f_y = speed * yaw rate (FRD); longitudinal: f_x = d speed / dt.
  std::vector<Complex> b_lat, m_lat, b_lon, m_lon;
  for (size_t j = 0; j < seg.size(); ++j) {
    b_lat.emplace_back(0.0, seg[j].speed * seg[j].w.z());
    m_lat.emplace_back(seg[j].f.x(), seg[j].f.y());
    // The speed change between two segments' middles against the mean force of the two.
    if (j > 0 && seg[j].chained) {
      const Vector3d f = 0.5 * (seg[j - 1].f + seg[j].f);
      b_lon.emplace_back((seg[j].speed - seg[j - 1].speed) / (seg[j].t_mid - seg[j - 1].t_mid),
                         0.0);
      m_lon.emplace_back(f.x(), f.y());
    }
  }
  // Both channels' angles, weighted by their inverse variances.
  Complex sum = 0.0;
  double info = 0.0;
  std::ostringstream used;
  used.precision(2);
  for (const auto& [name, fit] : {std::pair{"turns", fit_channel(b_lat, m_lat)},
                                  std::pair{"speed changes", fit_channel(b_lon, m_lon)}}) {
    if (!fit.ok) continue;
    const double w = 1.0 / (fit.sigma_rad * fit.sigma_rad);
    sum += w * std::polar(1.0, fit.angle_rad);
    info += w;
    used << (used.tellp() > 0 ? ", " : "") << name << " " << -fit.angle_rad * kRadToDeg << " +- "
         << fit.sigma_rad * kRadToDeg << " deg";
  }
  if (info == 0.0 || 1.0 / std::sqrt(info) > kYawCheckMaxSigma_rad) return;  // cannot tell
  const double psi = -std::arg(sum);  // sensor yaw w.r.t. the body (rad)
  if (std::abs(psi) <= 0.25 * kPi) return;
  double psi_q = 0.5 * kPi * std::round(psi / (0.5 * kPi));
  if (psi_q < -0.75 * kPi) psi_q = kPi;  // name 180, not -180
  const Matrix3d fix = Eigen::AngleAxisd(psi_q, Vector3d::UnitZ()).toRotationMatrix();
  std::ostringstream os;
  os << "fuse: IMU mounting: in the first " << std::lround(kYawCheckSpan_s)
     << " s of motion the horizontal specific force does not follow the motion of the fixes as a "
        "correctly mounted IMU's does (lateral = speed * yaw rate, longitudinal = speed change; "
     << used.str() << "): the IMU is turned " << std::lround(psi_q * kRadToDeg)
     << " deg about z (fit: " << std::lround(psi * kRadToDeg)
     << " deg); imu.mounting_rpy_deg: " << rpy_text(rpy_deg_of_rotation(fix * mounting(opt)))
     << " fits (configured: " << rpy_text(opt.mounting_rpy_deg) << ")";
  throw InputError(os.str());
}

}  // namespace plnav::fgo::detail
