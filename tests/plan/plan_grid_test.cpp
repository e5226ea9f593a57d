// grid.csv: PDOP, HDOP and VDOP per point (mean and the objective's statistic, before and after)
// with nine significant digits, against the reference path (satellites predicted at the point,
// dop_from_geometry()), and the statistic the stdout summary prints once.
#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include <gtest/gtest.h>

#include "plan_test_util.hpp"
#include "plnav/core/constants.hpp"
#include "plnav/plan/plan.hpp"

namespace plnav::plan {
namespace {

std::string small_plan(const std::string& objective) {
  return "site:\n"
         "  origin_llh_deg_m: [48.0800, 11.6380, 603.0]\n"
         "  nav_file: " +
         plan_test::nav_path() +
         "\n"
         "area:\n"
         "  grid: {east_m: [-40, 40], north_m: [-30, 30], spacing_m: 20, antenna_height_m: 1.5}\n"
         "time: {start: \"2022-01-01 18:00:00\", duration_s: 3600, step_s: 600}\n"
         "signals:\n"
         "  fixed_pseudolites: [{id: PL01, position_enu_m: [-66, -24, 3]}]\n"
         "candidates:\n"
         "  k: 1\n"
         "  sites: [{id: A, position_enu_m: [60, 60, 10]}, {id: B, position_enu_m: [15, -42, "
         "30]}, {id: C, position_enu_m: [10, 45, 8]}]\n" +
         objective;
}

/// grid.csv as rows of named columns.
std::vector<std::map<std::string, double>> parse_csv(const std::string& text,
                                                     std::vector<std::string>& header) {
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  header.clear();
  std::stringstream hs(line);
  for (std::string x; std::getline(hs, x, ',');)
    header.push_back(x);
  std::vector<std::map<std::string, double>> rows;
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::map<std::string, double> r;
    size_t i = 0;
    for (std::string x; std::getline(ls, x, ','); ++i)
      r[header.at(i)] = std::stod(x);
    EXPECT_EQ(i, header.size());
    rows.push_back(r);
  }
  return rows;
}

double nearest_rank_p95(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[size_t(std::ceil(0.95 * double(v.size()))) - 1];
}

TEST(PlanGrid, EveryDopPerPointWithNineDigits) {
  const PlanRun run = run_plan(parse_plan_config(
      small_plan("objective: {metric: vdop, statistic: p95}\n"), "PLAN.yaml", ""));
  std::vector<std::string> header;
  const auto rows = parse_csv(plan_grid_csv(run), header);
  const std::vector<std::string> expected = {"e_m",
                                             "n_m",
                                             "u_m",
                                             "lat_deg",
                                             "lon_deg",
                                             "h_m",
                                             "pdop_mean_before",
                                             "pdop_mean_after",
                                             "pdop_p95_before",
                                             "pdop_p95_after",
                                             "hdop_mean_before",
                                             "hdop_mean_after",
                                             "hdop_p95_before",
                                             "hdop_p95_after",
                                             "vdop_mean_before",
                                             "vdop_mean_after",
                                             "vdop_p95_before",
                                             "vdop_p95_after",
                                             "unsolvable_share_before",
                                             "unsolvable_share_after",
                                             "lt4_share_before",
                                             "lt4_share_after"};
  EXPECT_EQ(header, expected);
  ASSERT_EQ(rows.size(), run.points_enu_m.size());
  ASSERT_EQ(run.result.best.sites.size(), 1u);

  const EphemerisStore store(read_rinex_nav(plan_test::nav_path()));
  const EnuFrame f(ecef_from_llh(plan_test::origin()));
  const std::vector<Eigen::Vector3d> before = {f.ecef_from_enu({-66, -24, 3})};
  std::vector<Eigen::Vector3d> after = before;
  after.push_back(run.candidates[size_t(run.result.best.sites[0])].ecef_m);
  double worst = 0.0;
  for (size_t p = 0; p < rows.size(); ++p) {
    const Eigen::Vector3d x = f.ecef_from_enu(run.points_enu_m[p]);
    for (const auto& [when, pls] : {std::pair{"before", before}, std::pair{"after", after}}) {
      std::map<std::string, std::vector<double>> v;
      for (const GpsTime& t : run.epochs) {
        const auto sats = plan_test::satellite_rows(store, t, x, 4, 15 * kDegToRad);
        const Dop d = plan_test::reference_dop(sats, x, pls);
        ASSERT_TRUE(d.valid());
        v["pdop"].push_back(d.pdop);
        v["hdop"].push_back(d.hdop);
        v["vdop"].push_back(d.vdop);
      }
      for (const auto& [m, values] : v) {
        double mean = 0.0;
        for (double y : values)
          mean += y / double(values.size());
        const double in_mean = rows[p].at(m + "_mean_" + when);
        const double in_p95 = rows[p].at(m + "_p95_" + when);
        // Nine significant digits (5e-9 relative) on top of the kernels' ~1e-9 against
        // dop_from_geometry; six decimals (the old file) would be 5e-7 off.
        EXPECT_NEAR(in_mean, mean, 2e-8 * mean) << m << " " << when << " " << p;
        EXPECT_NEAR(in_p95, nearest_rank_p95(values), 2e-8 * mean) << m << " " << when;
        worst = std::max(worst, std::abs(in_mean - mean) / mean);
      }
    }
  }
  std::printf("grid.csv against the reference DOP: worst relative %.2e\n", worst);
}

TEST(PlanGrid, WeightedObjectiveWritesTheLsSigmas) {
  const PlanRun run = run_plan(parse_plan_config(
      small_plan("objective: {metric: sigma3d_m, statistic: mean}\n"), "PLAN.yaml", ""));
  std::vector<std::string> header;
  const auto rows = parse_csv(plan_grid_csv(run), header);
  ASSERT_EQ(header.size(), 6u + 6u + 4u);
  EXPECT_EQ(header[6], "sigma3d_m_mean_before");
  EXPECT_EQ(header[8], "sigma_h_m_mean_before");
  EXPECT_EQ(header[10], "sigma_v_m_mean_before");
  // 3D^2 = horizontal^2 + vertical^2 at every sample, so the per-point means obey the
  // triangle inequalities of the root-sum-square: h, v <= 3D <= h + v.
  for (const auto& r : rows) {
    EXPECT_LE(r.at("sigma_h_m_mean_after"), r.at("sigma3d_m_mean_after") * (1 + 1e-9));
    EXPECT_LE(r.at("sigma_v_m_mean_after"), r.at("sigma3d_m_mean_after") * (1 + 1e-9));
    EXPECT_LE(r.at("sigma3d_m_mean_after"),
              (r.at("sigma_h_m_mean_after") + r.at("sigma_v_m_mean_after")) * (1 + 1e-9));
  }
}

// The summary names the statistic once in the objective line and prints each statistic once
// per set: "mean" appeared twice on every set line ("mean 2.000 ... mean 2.000").
TEST(PlanSummary, EachStatisticOncePerSet) {
  const PlanRun run =
      run_plan(parse_plan_config(small_plan("objective: {metric: pdop}\n"), "PLAN.yaml", ""));
  std::istringstream in(plan_summary(run));
  int set_lines = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.find("<4 signals") == std::string::npos) continue;
    ++set_lines;
    for (const char* word : {"mean ", "p95 ", "max "}) {
      const size_t first = line.find(word);
      ASSERT_NE(first, std::string::npos) << line;
      EXPECT_EQ(line.find(word, first + 1), std::string::npos) << "twice: " << line;
    }
  }
  EXPECT_EQ(set_lines, 3);  // no new PL, best single, chosen
  EXPECT_NE(plan_summary(run).find("the chosen set is optimal"), std::string::npos);
}

}  // namespace
}  // namespace plnav::plan
