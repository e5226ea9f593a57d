// Velocity errors against closed-form cases: a straight line at a known speed with a known
// velocity bias gives exactly that RMS; references or estimates without velocities give none;
// the results outputs carry the figures; the clock plot panels.

#include <cmath>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "plnav/core/geodesy.hpp"
#include "plnav/eval/interpolate.hpp"
#include "plnav/eval/metrics.hpp"
#include "plnav/eval/plots.hpp"
#include "plnav/eval/results.hpp"

namespace plnav {
namespace {

const GpsTime kVt0 = GpsTime::from_week_tow(2380, 1000.0);
const Llh kVelSite{40.0967, -105.147, 1601.0};
const Eigen::Vector3d kVelZero = Eigen::Vector3d::Zero();

/// A walk due north-east at 1.5 m/s (ENU velocity (1.2, 0.9, 0)) plus a constant acceleration
/// a_enu, 4 Hz, 40 s, with velocities when with_velocity.
std::vector<TrajectoryPoint> vel_straight_line(bool with_velocity, const Eigen::Vector3d& a_enu) {
  const EnuFrame f(ecef_from_llh(kVelSite));
  const Eigen::Matrix3d r_ecef_enu = f.rot_enu_ecef().transpose();
  const Eigen::Vector3d v_enu(1.2, 0.9, 0.0);
  std::vector<TrajectoryPoint> t;
  for (int i = 0; i <= 160; ++i) {
    const double s = 0.25 * i;
    TrajectoryPoint p;
    p.time = kVt0 + s;
    p.p_ecef_m = f.ecef_from_enu(v_enu * s + 0.5 * a_enu * s * s);
    p.v_ecef_m_s = r_ecef_enu * (v_enu + a_enu * s);
    p.has_velocity = with_velocity;
    t.push_back(p);
  }
  return t;
}

/// The reference shifted by dt_s (estimate epochs between the reference's) with an ENU velocity
/// bias b_enu added.
std::vector<TrajectoryPoint> vel_biased(const std::vector<TrajectoryPoint>& ref, double dt_s,
                                        const Eigen::Vector3d& b_enu,
                                        const Eigen::Vector3d& a_enu) {
  const Eigen::Matrix3d r_ecef_enu = EnuFrame(ecef_from_llh(kVelSite)).rot_enu_ecef().transpose();
  std::vector<TrajectoryPoint> e;
  for (size_t i = 0; i + 1 < ref.size(); ++i) {
    TrajectoryPoint p = ref[i];
    p.time = p.time + dt_s;
    // Velocity at the shifted time: exact for constant acceleration.
    p.v_ecef_m_s = ref[i].v_ecef_m_s + r_ecef_enu * (a_enu * dt_s) + r_ecef_enu * b_enu;
    p.has_velocity = true;
    e.push_back(p);
  }
  return e;
}

TEST(VelocityError, KnownBiasGivesThatRmsExactly) {
  // Bias (0.03, -0.04, 0.12) m/s: horizontal 0.05, 3D 0.13 at every epoch, so RMS = max =
  // those. ENU is taken at each true point: over 60 m the frame turns by 1e-5 rad, i.e. a
  // 1e-6 m/s change of a 0.13 m/s vector; tolerance 1e-5 m/s.
  const Eigen::Vector3d b(0.03, -0.04, 0.12);
  for (const Eigen::Vector3d& a : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.2, -0.1, 0.05)}) {
    const auto ref = vel_straight_line(true, a);
    for (double dt : {0.0, 0.1, 0.125}) {  // on and between the reference epochs
      const ErrorSeries s = compute_errors(vel_biased(ref, dt, b, a), ref);
      const Metrics m = compute_metrics(s);
      ASSERT_EQ(m.v_epochs, 160) << dt;
      EXPECT_NEAR(m.v_rmse_2d_m_s, 0.05, 1e-5) << dt;
      EXPECT_NEAR(m.v_max_2d_m_s, 0.05, 1e-5) << dt;
      EXPECT_NEAR(m.v_rmse_3d_m_s, 0.13, 1e-5) << dt;
      EXPECT_LT((m.v_mean_enu_m_s - b).norm(), 1e-5) << dt;
    }
  }
}

TEST(VelocityError, RmsOfAlternatingBiasIsItsMagnitude) {
  // +b on even epochs, -b on odd: the mean is 0, RMS still |b| (not a mean of signed errors).
  const auto ref = vel_straight_line(true, Eigen::Vector3d::Zero());
  auto est = vel_biased(ref, 0.0, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  const Eigen::Matrix3d r_ecef_enu = EnuFrame(ecef_from_llh(kVelSite)).rot_enu_ecef().transpose();
  for (size_t i = 0; i < est.size(); ++i)
    est[i].v_ecef_m_s += r_ecef_enu * Eigen::Vector3d(i % 2 ? -0.3 : 0.3, 0.4, 0.0);
  const Metrics m = compute_metrics(compute_errors(est, ref));
  // Horizontal errors alternate (0.3, 0.4) and (-0.3, 0.4): both 0.5 m/s.
  EXPECT_NEAR(m.v_rmse_2d_m_s, 0.5, 1e-5);
  EXPECT_NEAR(m.v_mean_enu_m_s.x(), 0.0, 1e-5);
  EXPECT_NEAR(m.v_mean_enu_m_s.y(), 0.4, 1e-5);
}

TEST(VelocityError, NoneWithoutVelocitiesOnEitherSide) {
  const auto ref = vel_straight_line(true, Eigen::Vector3d::Zero());
  const auto ref_no_v = vel_straight_line(false, Eigen::Vector3d::Zero());
  auto est_no_v = vel_biased(ref, 0.1, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  for (auto& p : est_no_v)
    p.has_velocity = false;
  for (const auto& [est, truth] :
       {std::pair{est_no_v, ref}, std::pair{vel_biased(ref, 0.1, kVelZero, kVelZero), ref_no_v}}) {
    const Metrics m = compute_metrics(compute_errors(est, truth));
    EXPECT_EQ(m.epochs, 160);  // the position errors are there
    EXPECT_EQ(m.v_epochs, 0);
    EXPECT_TRUE(std::isnan(m.v_rmse_2d_m_s));
    EXPECT_TRUE(std::isnan(m.v_rmse_3d_m_s));
  }
}

TEST(VelocityError, InterpolateVelocityRules) {
  auto ref = vel_straight_line(true, Eigen::Vector3d(0.4, 0.0, 0.0));
  // Linear in velocity is exact for constant acceleration.
  const Eigen::Matrix3d r_enu = EnuFrame(ecef_from_llh(kVelSite)).rot_enu_ecef();
  const auto v = interpolate_velocity(ref, kVt0 + 10.1);
  ASSERT_TRUE(v.has_value());
  EXPECT_NEAR((r_enu * *v).x(), 1.2 + 0.4 * 10.1, 1e-9);
  EXPECT_FALSE(interpolate_velocity(ref, kVt0 - 0.01).has_value());   // before the span
  EXPECT_TRUE(interpolate_velocity(ref, kVt0 - 0.0005).has_value());  // within 1 ms
  // A point without a velocity: no velocity on either side of it, an exact hit neither.
  ref[8].has_velocity = false;
  EXPECT_FALSE(interpolate_velocity(ref, kVt0 + 1.9).has_value());
  EXPECT_FALSE(interpolate_velocity(ref, kVt0 + 2.1).has_value());
  EXPECT_FALSE(interpolate_velocity(ref, kVt0 + 2.0).has_value());
  EXPECT_TRUE(interpolate_velocity(ref, kVt0 + 2.25).has_value());
  // A gap longer than max_gap_s.
  ref.erase(ref.begin() + 20, ref.begin() + 30);  // 5 s .. 7.25 s missing
  InterpOptions o;
  o.max_gap_s = 1.0;
  EXPECT_FALSE(interpolate_velocity(ref, kVt0 + 6.0, o).has_value());
  EXPECT_TRUE(interpolate_velocity(ref, kVt0 + 6.0).has_value());
}

TEST(VelocityError, ResultsCarryTheFiguresOrNull) {
  const auto ref = vel_straight_line(true, Eigen::Vector3d::Zero());
  const Metrics with = compute_metrics(
      compute_errors(vel_biased(ref, 0.0, Eigen::Vector3d(0.03, -0.04, 0.12), kVelZero), ref));
  const Metrics without = compute_metrics(compute_errors(vel_straight_line(false, kVelZero), ref));
  ExperimentResults r;
  r.experiment = "v";
  r.configuration("walk", {"walk"}).alg("fgo").per_seed.push_back(with);
  r.configuration("walk").alg("ls").per_seed.push_back(without);
  const nlohmann::json j = results_json(r);
  const auto& c = j["configurations"][0];
  EXPECT_NEAR(c["fgo"]["v_rmse_2d_m_s"].get<double>(), 0.05, 1e-5);
  EXPECT_NEAR(c["fgo"]["v_rmse_3d_m_s"].get<double>(), 0.13, 1e-5);
  EXPECT_EQ(c["fgo"]["v_epochs"].get<long>(), 160);
  EXPECT_TRUE(c["ls"]["v_rmse_2d_m_s"].is_null());
  EXPECT_EQ(c["ls"]["v_epochs"].get<long>(), 0);
  // Read back: the same figures.
  const ExperimentResults back = results_from_json(j, "r.json");
  const Metrics& b = back.configurations[0].find_alg("fgo")->per_seed[0];
  EXPECT_NEAR(b.v_max_2d_m_s, 0.05, 1e-5);
  EXPECT_EQ(b.v_epochs, 160);
  EXPECT_NEAR(b.v_mean_enu_m_s.z(), 0.12, 1e-5);
  // CSV: the velocity columns at the end, empty for NaN.
  const std::string csv = results_csv(r);
  EXPECT_NE(csv.find(",v_rmse_2d_m_s,v_max_2d_m_s,v_rmse_3d_m_s,v_epochs\n"), std::string::npos)
      << csv;
  EXPECT_NE(csv.find(",0.0500,0.0500,0.1300,160\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",,,,0\n"), std::string::npos) << csv;
  // Table: one row (fgo); none at all without velocities.
  const std::string t = velocity_text(r);
  EXPECT_NE(t.find("velocity error"), std::string::npos);
  EXPECT_NE(t.find("0.050"), std::string::npos) << t;
  EXPECT_NE(t.find("0.130"), std::string::npos) << t;
  EXPECT_EQ(t.find("LS"), std::string::npos) << t;
  EXPECT_NE(velocity_markdown(r).find("| walk | FGO | 160 | 0.050 | 0.050 | 0.130 |"),
            std::string::npos)
      << velocity_markdown(r);
  ExperimentResults none;
  none.configuration("walk", {"walk"}).alg("ls").per_seed.push_back(without);
  EXPECT_EQ(velocity_text(none), "");
  EXPECT_EQ(velocity_markdown(none), "");
}

TEST(ClockPlot, TwoPanelsOfTheClockPointsOnly) {
  NamedTrajectory n{"tc", vel_straight_line(true, kVelZero)};
  EXPECT_TRUE(clock_time_plots(n, kVt0).empty());  // no clock: no plot
  for (size_t i = 0; i < n.points.size(); i += 2) {
    n.points[i].has_clock = true;
    n.points[i].clock_drift_m_s = -68.7;
    n.points[i].clock_m = 1000.0 - 68.7 * 0.25 * static_cast<double>(i);
  }
  const std::vector<SvgPlot> p = clock_time_plots(n, kVt0);
  ASSERT_EQ(p.size(), 2u);
  ASSERT_EQ(p[0].series.size(), 1u);
  EXPECT_EQ(p[0].y_label, "clock drift (m/s)");
  EXPECT_EQ(p[1].y_label, "clock (m)");
  ASSERT_EQ(p[0].series[0].xy.size(), 81u);  // every second point of 161
  EXPECT_DOUBLE_EQ(p[0].series[0].xy[3].y(), -68.7);
  EXPECT_DOUBLE_EQ(p[1].series[0].xy[1].x(), 0.5);
  EXPECT_DOUBLE_EQ(p[1].series[0].xy[1].y(), 1000.0 - 68.7 * 0.5);
  const std::string svg = render_svg_stack(p);
  EXPECT_EQ(svg.rfind("<svg xmlns=", 0), 0u);
  EXPECT_NE(svg.find("clip-path=\"url(#plotarea0)\""), std::string::npos);
  EXPECT_NE(svg.find("clip-path=\"url(#plotarea1)\""), std::string::npos);
  EXPECT_NE(svg.find("<svg x=\"0\" y=\"300\""), std::string::npos);  // second panel below
  EXPECT_NE(svg.find("data-label=\"clock_drift_m_s\""), std::string::npos);
}

}  // namespace
}  // namespace plnav
