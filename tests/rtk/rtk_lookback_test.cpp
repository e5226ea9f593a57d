// success_rate_lookback on the MatRTKLIB pair (GPS L1, kinematic): the full set's bootstrap
// success rate (min_success_rate 0.999) stays below 0.999 for the first ~10 epochs of an L1-only
// float, so without the lookback those epochs are float; with it they inherit the first fix that
// passes every test (same arcs, same integers) and the run is fixed from epoch 0, as RTKLIB's.
// Truth: rover_position.txt (DATA.md).
#include <gtest/gtest.h>

#include "common/test_data.hpp"
#include "plnav/rtk/rtk.hpp"
#include "rtk/eng_real.hpp"

namespace plnav::rtk {
namespace {

TEST(RtkLookback, MatrtklibL1EarlyEpochsFixedOnlyThroughLookback) {
  PLNAV_DATA_OR_SKIP(dir, "matrtklib_static_mosaic");
  const auto& p = test::eng_matrtklib_cached(dir, "G", 1);
  ASSERT_EQ(p.epochs.size(), 301u);
  RtkOptions o;  // the opt-in profile: full-set success rate 0.999 with the lookback
  o.min_success_rate = 0.999;
  o.success_rate_lookback = true;
  const RtkRun with = run_rtk(p.epochs, p.base_ecef_m, o);
  o.success_rate_lookback = false;
  const RtkRun without = run_rtk(p.epochs, p.base_ecef_m, o);
  const auto fw = test::eng_figures(with, test::eng_matrtklib_rover());
  const auto fo = test::eng_figures(without, test::eng_matrtklib_rover());
  // Measured: without the lookback the first fix is epoch 9 (292/301); with it 301/301 from 0.
  EXPECT_GE(fo.first_fix, 3);  // the success-rate test does hold the first epochs back
  EXPECT_EQ(fw.fixed, 301);
  EXPECT_EQ(fw.first_fix, 0);
  EXPECT_EQ(with.counts.at("fix_lookback"), fw.fixed - fo.fixed);
  // The epochs fixed through the lookback are as close to the truth as the others: a wrong
  // integer would move them by centimetres (L1: 0.19 m per cycle), the fixed ones are within
  // 1 cm (RtkReal.MatrtklibGpsL1Kinematic).
  const Eigen::Vector3d truth = test::eng_matrtklib_rover();
  for (int k = 0; k < fo.first_fix; ++k) {
    ASSERT_EQ(with.epochs[k].quality, Quality::kFixed) << k;
    EXPECT_LT((with.epochs[k].p_ecef_m - truth).norm(), 0.03) << k;
  }
}

}  // namespace
}  // namespace plnav::rtk
