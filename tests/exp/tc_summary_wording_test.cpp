// The wording of the TC summary's carrier-phase part that bench/tc_phase_fl_seeds.sh parses from
// `plnav run`'s log (src/exp/fgo_summary.hpp): "fixed lag: ...; gap returns ... new arcs" and
// "N held relations into the prior, M prior conflicts", whose N and M the script takes as awk
// fields 1 and 7. A rename here would silently empty the script's prior_holds= / prior_conflicts=
// columns; this test fails instead. The same patterns as the script's grep -o.
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "exp/fgo_summary.hpp"

namespace plnav::exp {
namespace {

fgo::TightResult tsw_result(long prior_holds, long prior_conflicts) {
  fgo::TightResult r;
  r.ar_updates = 61;
  r.ar_fixed_updates = 54;
  r.ar_validation_failures = 1;
  r.phase_bridged = 2;
  r.phase_bridge_rejected = 3;
  r.ar_prior_holds = prior_holds;
  r.ar_prior_conflicts = prior_conflicts;
  return r;
}

/// Whitespace-separated fields of s (awk's default split).
std::vector<std::string> tsw_fields(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> f;
  for (std::string w; in >> w;)
    f.push_back(w);
  return f;
}

TEST(TcSummaryWording, PriorHoldsAndConflictsAsTheSeedsScriptReadsThem) {
  const std::string s = detail::carrier_phase_summary(tsw_result(8, 2), PhaseRowCounts{});
  std::smatch m;
  ASSERT_TRUE(std::regex_search(
      s, m, std::regex("[0-9]* held relations into the prior, [0-9]* prior conflicts")))
      << s;
  const std::vector<std::string> f = tsw_fields(m.str());
  ASSERT_EQ(f.size(), 9u) << m.str();
  EXPECT_EQ(f[0], "8");  // awk $1: prior_holds=
  EXPECT_EQ(f[6], "2");  // awk $7: prior_conflicts=
  ASSERT_TRUE(std::regex_search(s, m, std::regex("fixed lag: [^;]*; gap returns [^;]*new arcs")))
      << s;
  EXPECT_NE(m.str().find("61 AR updates, 54 fixed, 1 released"), std::string::npos) << m.str();
  EXPECT_NE(m.str().find("2 bridged, 3 new arcs"), std::string::npos) << m.str();
}

TEST(TcSummaryWording, NoPriorPhraseWithoutPriorHolds) {
  // tight.ar_prior_hold_updates off (the default): no phrase, so the script prints no columns.
  const std::string s = detail::carrier_phase_summary(tsw_result(0, 0), PhaseRowCounts{});
  EXPECT_EQ(s.find("held relations into the prior"), std::string::npos) << s;
}

}  // namespace
}  // namespace plnav::exp
