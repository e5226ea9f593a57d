// The per-epoch Doppler velocity LS (gnss/velocity_ls.hpp) against a closed-form truth: range
// rates generated from a known antenna velocity and clock drift with the model of the header
// (the TC range-rate factor's), noise-free and with Gaussian noise at the stated sigma.
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include "common/nees.hpp"
#include "ls_synthetic.hpp"
#include "plnav/core/geodesy.hpp"
#include "plnav/gnss/velocity_ls.hpp"

namespace plnav {
namespace {

const Eigen::Vector3d kVel(2.1, -1.3, 0.4);  // |v| 2.5 m/s  // antenna velocity, ECEF (m/s)
constexpr double kDrift_m_s = 17.5;          // relative clock drift (m/s)

/// Five GPS-like satellites (moving at ~3.9 km/s) and two pseudolites ~60-110 m away; the base
/// 120 m from the rover (its line of sight gives the constant term).
std::vector<RangeRateRow> rate_geometry(const Eigen::Vector3d& p, double sigma) {
  const Eigen::Vector3d base = p + Eigen::Vector3d(80.0, -60.0, 70.0);
  std::vector<RangeRateRow> out;
  const double az_el[5][2] = {{10, 75}, {100, 30}, {200, 20}, {290, 45}, {160, 55}};
  int k = 0;
  for (const auto& ae : az_el) {
    RangeRateRow o;
    o.tx_ecef_m = test::at_az_el(p, ae[0], ae[1], 2.2e7);
    o.tx_vel_m_s = Eigen::Vector3d(3000.0, -1500.0 + 400.0 * k, 2000.0 - 300.0 * k);
    o.constant_m_s = (o.tx_ecef_m - base).normalized().dot(o.tx_vel_m_s);
    o.sigma_m_s = sigma;
    out.push_back(o);
    ++k;
  }
  for (const auto& ae : {std::array<double, 2>{250, 2}, std::array<double, 2>{20, 15}}) {
    RangeRateRow o;
    o.tx_ecef_m = test::at_az_el(p, ae[0], ae[1], ae[1] > 10 ? 110.0 : 60.0);
    o.sigma_m_s = sigma;
    out.push_back(o);
  }
  return out;
}

/// observed = u·(v_tx − v) − constant + drift (+ noise).
void observe(std::vector<RangeRateRow>& obs, const Eigen::Vector3d& p,
             std::mt19937_64* gen = nullptr) {
  std::normal_distribution<double> nd(0.0, 1.0);
  for (RangeRateRow& o : obs) {
    const Eigen::Vector3d u = (o.tx_ecef_m - p).normalized();
    o.observed_m_s = u.dot(o.tx_vel_m_s - kVel) - o.constant_m_s + kDrift_m_s;
    if (gen) o.observed_m_s += o.sigma_m_s * nd(*gen);
  }
}

TEST(VelocityLs, NoiseFreeRecoversVelocityAndDrift) {
  const Eigen::Vector3d p = test::rover_ecef();
  for (size_t n : {4u, 5u, 7u}) {  // exactly determined, redundant GPS, GPS + 2 PLs
    std::vector<RangeRateRow> obs = rate_geometry(p, 0.05);
    obs.resize(n);  // the first n: 4 or 5 satellites, or all 5 + the 2 PLs
    observe(obs, p);
    const VelocityFit f = solve_velocity(obs, p);
    ASSERT_TRUE(f.ok()) << n;
    EXPECT_EQ(f.used, static_cast<int>(obs.size()));
    // Exact data: only rounding of ~4e3 m/s terms (1e-12 relative).
    EXPECT_LT((f.v_ant_ecef_m_s - kVel).norm(), 1e-7) << n;
    EXPECT_NEAR(f.clock_drift_m_s, kDrift_m_s, 1e-7) << n;
    EXPECT_LT(f.chi2, 1e-10);
  }
}

// Monte Carlo: the velocity errors are chi2-consistent with cov_v (tests/common/nees.hpp: 99.9 %
// interval, 2 P and P / 2 rejected), and the mean post-fit chi2 is n − 4 = 3.
TEST(VelocityLs, CovarianceIsConsistent) {
  const Eigen::Vector3d p = test::rover_ecef();
  std::mt19937_64 gen(7);
  test::NeesSum nees, twice, half;
  double chi2 = 0.0;
  const int kEpochs = 600;  // 1800 dof: the accepted average per dof is 1 +- 0.08
  for (int i = 0; i < kEpochs; ++i) {
    std::vector<RangeRateRow> obs = rate_geometry(p, i % 2 ? 0.03 : 0.2);
    observe(obs, p, &gen);
    const VelocityFit f = solve_velocity(obs, p);
    ASSERT_TRUE(f.ok());
    const Eigen::Vector3d e = f.v_ant_ecef_m_s - kVel;
    nees.add(e, f.cov_v_ecef_m2_s2);
    twice.add(e, (2.0 * f.cov_v_ecef_m2_s2).eval());
    half.add(e, (0.5 * f.cov_v_ecef_m2_s2).eval());
    chi2 += f.chi2;
  }
  EXPECT_TRUE(nees.consistent()) << nees.average_per_dof();
  EXPECT_FALSE(twice.consistent());
  EXPECT_FALSE(half.consistent());
  // chi2(3) per epoch: mean 3, std of the mean sqrt(6 / 600) = 0.1; 4 sigma.
  EXPECT_NEAR(chi2 / kEpochs, 3.0, 0.4);
}

// The LS position handed to the fit is off by dp ~ N(0, P), P = diag(4, 4, 9) m²: through the
// pseudolites' lines of sight (60 and 110 m away, antenna at 2.5 m/s) that is ~0.05-0.1 m/s of
// range-rate error against sigma 0.03. Ignoring P the velocity covariance is over-confident
// (rejected); with P (the GLS of the header) the NEES is consistent at 99.9 %.
TEST(VelocityLs, PositionCovarianceMakesNearPseudolitesConsistent) {
  const Eigen::Vector3d p = test::rover_ecef();
  const Eigen::Vector3d sd(2.0, 2.0, 3.0);
  const Eigen::Matrix3d R = rot_enu_from_ecef(llh_from_ecef(p)).transpose();  // ENU -> ECEF
  const Eigen::Matrix3d P = R * sd.array().square().matrix().asDiagonal() * R.transpose();
  std::mt19937_64 gen(11);
  std::normal_distribution<double> nd(0.0, 1.0);
  test::NeesSum with_p, without_p;
  for (int i = 0; i < 600; ++i) {
    std::vector<RangeRateRow> obs = rate_geometry(p, 0.03);
    observe(obs, p, &gen);
    const Eigen::Vector3d dp =
        R * Eigen::Vector3d(sd[0] * nd(gen), sd[1] * nd(gen), sd[2] * nd(gen));
    const VelocityFit a = solve_velocity(obs, p + dp, &P), b = solve_velocity(obs, p + dp);
    ASSERT_TRUE(a.ok() && b.ok());
    with_p.add((a.v_ant_ecef_m_s - kVel).eval(), a.cov_v_ecef_m2_s2);
    without_p.add((b.v_ant_ecef_m_s - kVel).eval(), b.cov_v_ecef_m2_s2);
  }
  std::printf("velocity NEES per dof with the position covariance %.3f, without %.3f\n",
              with_p.average_per_dof(), without_p.average_per_dof());
  EXPECT_TRUE(with_p.consistent()) << with_p.average_per_dof();
  EXPECT_FALSE(without_p.consistent()) << without_p.average_per_dof();
  Eigen::Matrix3d bad = P;
  bad(0, 0) = std::nan("");
  std::vector<RangeRateRow> obs = rate_geometry(p, 0.03);
  observe(obs, p);
  EXPECT_EQ(solve_velocity(obs, p, &bad).status, VelocityStatus::kFailed);
}

TEST(VelocityLs, TooFewAndFailedFitsGiveNoVelocity) {
  const Eigen::Vector3d p = test::rover_ecef();
  std::vector<RangeRateRow> obs = rate_geometry(p, 0.05);
  observe(obs, p);
  std::vector<RangeRateRow> three(obs.begin(), obs.begin() + 3);
  EXPECT_EQ(solve_velocity(three, p).status, VelocityStatus::kTooFew);
  EXPECT_EQ(solve_velocity({}, p).status, VelocityStatus::kTooFew);
  // Four transmitters in one direction: the velocity across it is unobservable.
  std::vector<RangeRateRow> same(4, obs[0]);
  EXPECT_EQ(solve_velocity(same, p).status, VelocityStatus::kFailed);
  std::vector<RangeRateRow> bad = obs;
  bad[2].sigma_m_s = 0.0;
  EXPECT_EQ(solve_velocity(bad, p).status, VelocityStatus::kFailed);
  bad = obs;
  bad[1].observed_m_s = std::nan("");
  EXPECT_EQ(solve_velocity(bad, p).status, VelocityStatus::kFailed);
  bad = obs;
  bad[5].tx_ecef_m = p;  // transmitter at the antenna: no line of sight
  EXPECT_EQ(solve_velocity(bad, p).status, VelocityStatus::kFailed);
  EXPECT_FALSE(solve_velocity(obs, Eigen::Vector3d::Constant(std::nan(""))).ok());
  EXPECT_STREQ(to_string(VelocityStatus::kTooFew), "too_few");
}

}  // namespace
}  // namespace plnav
