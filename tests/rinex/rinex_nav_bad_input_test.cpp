// Bad and unusual navigation input: InputError naming file and line, or a counted skip.
// Each case edits a small valid snippet taken from the real files of ../shared/data.
#include <gtest/gtest.h>

#include <random>

#include "common/test_data.hpp"
#include "plnav/core/error.hpp"
#include "plnav/rinex/rinex_nav.hpp"
#include "rinex/rinex_bad_input.hpp"

namespace plnav {
namespace {

// RINEX 3.04 mixed (from matrtklib base.nav): header lines 1-10; G05 11-18; R01 19-22 (4 lines);
// E04 I/NAV 23-30; C01 31-38; E04 F/NAV (data sources 258) 39-46.
const std::string kNav3 =
    R"(     3.04           N: GNSS NAV DATA    M: MIXED            RINEX VERSION / TYPE
sbf2rin-15.9.0                          20240624 104231 UTC PGM / RUN BY / DATE 
GPSA   1.8626E-08  2.2352E-08 -1.1921E-07 -5.9605E-08       IONOSPHERIC CORR    
GPSB   1.2902E+05  1.6384E+05 -1.9661E+05 -2.6214E+05       IONOSPHERIC CORR    
GAL    1.6175E+02  6.6016E-01  1.9379E-02  0.0000E+00       IONOSPHERIC CORR    
GPUT -9.3132257462E-10-7.993605777E-15 319488 2320          TIME SYSTEM CORR    
GAUT  9.3132257462E-10 0.000000000E+00  86400 2320          TIME SYSTEM CORR    
GAGP -3.6961864680E-09 3.108624469E-15  86400 2320          TIME SYSTEM CORR    
    18                                                      LEAP SECONDS        
                                                            END OF HEADER       
G05 2024 06 24 10 00 00-1.774230040610E-04-1.364242052659E-12 0.000000000000E+00
     7.200000000000E+01-9.821875000000E+01 4.293035965037E-09 1.714815412488E+00
    -5.291774868965E-06 5.927642923780E-03 1.830980181694E-06 5.153635631561E+03
     1.224000000000E+05 3.352761268616E-08 2.520897825810E+00-5.774199962616E-08
     9.719266524177E-01 3.536250000000E+02 1.273307347665E+00-8.275344701323E-09
    -2.610823036973E-10 1.000000000000E+00 2.320000000000E+03 0.000000000000E+00
     2.000000000000E+00 0.000000000000E+00-1.071020960808E-08 7.200000000000E+01
     1.152180000000E+05 4.000000000000E+00
R01 2024 06 24 08 15 00 8.934084326029E-05 9.094947017729E-13 1.152000000000E+05
    -1.373688769531E+04-1.554378509521E+00 9.313225746155E-10 0.000000000000E+00
    -3.309238281250E+03-2.458472251892E+00 1.862645149231E-09 1.000000000000E+00
     2.124241259766E+04-1.386628150940E+00-1.862645149231E-09 0.000000000000E+00
E04 2024 06 24 08 00 00-4.288260824978E-04-9.166001291305E-12 0.000000000000E+00
     6.500000000000E+01-1.331562500000E+02 2.712612991219E-09 1.450514434286E+00
    -6.210058927536E-06 3.254675539210E-04 1.124665141106E-05 5.440636682510E+03
     1.152000000000E+05-1.862645149231E-09-2.626136897440E+00 2.980232238770E-08
     9.617908215797E-01 1.019375000000E+02-1.068999055553E+00-5.213788603794E-09
     4.478757986819E-10 5.170000000000E+02 2.320000000000E+03
     3.120000000000E+00 0.000000000000E+00-1.629814505577E-09-2.328306436539E-09
     1.160750000000E+05
C01 2024 06 24 08 00 00 9.039411088452E-04 2.186695269302E-12 0.000000000000E+00
     1.000000000000E+00 3.987812500000E+02 1.168655822063E-08-7.785119710056E-01
     1.305714249611E-05 2.352053998038E-04-1.721968874335E-05 6.493358730316E+03
     1.152000000000E+05 3.771856427193E-08-1.376223151778E+00-3.306195139885E-08
     6.493194956776E-02 5.192812500000E+02 5.103894865136E-01-1.047865076358E-08
     2.235807416067E-10 0.000000000000E+00 9.640000000000E+02 0.000000000000E+00
     2.000000000000E+00 0.000000000000E+00-4.900000000000E-09-1.000000000000E-08
     1.152276000000E+05 0.000000000000E+00
E04 2024 06 24 08 00 00-4.288259660825E-04-9.166001291305E-12 0.000000000000E+00
     6.500000000000E+01-1.331562500000E+02 2.712612991219E-09 1.450514434286E+00
    -6.210058927536E-06 3.254675539210E-04 1.124665141106E-05 5.440636682510E+03
     1.152000000000E+05-1.862645149231E-09-2.626136897440E+00 2.980232238770E-08
     9.617908215797E-01 1.019375000000E+02-1.068999055553E+00-5.213788603794E-09
     4.478757986819E-10 2.580000000000E+02 2.320000000000E+03
     3.120000000000E+00 0.000000000000E+00-1.629814505577E-09 0.000000000000E+00
     1.161400000000E+05
)";

// RINEX 2 GPS (from IGS brdc0010.22n): header lines 1-8; G01 9-16; G02 17-24.
const std::string kNav2 =
    R"(     2              NAVIGATION DATA                         RINEX VERSION / TYPE
CCRINEXN V1.6.0 UX  CDDIS               02-JAN-22 18:31     PGM / RUN BY / DATE 
IGS BROADCAST EPHEMERIS FILE                                COMMENT             
    0.1211D-07 -0.7451D-08 -0.5960D-07  0.1192D-06          ION ALPHA           
    0.1167D+06 -0.2458D+06 -0.6554D+05  0.1114D+07          ION BETA            
    0.279396772385D-08 0.799360577730D-14   147456     2191 DELTA-UTC: A0,A1,T,W
    18                                                      LEAP SECONDS        
                                                            END OF HEADER       
 1 22  1  1  0  0  0.0 0.469126738608D-03-0.100044417195D-10 0.000000000000D+00
    0.390000000000D+02-0.141125000000D+03 0.398838041777D-08-0.624294238235D+00
   -0.736303627491D-05 0.112181392033D-01 0.469572842121D-05 0.515367499542D+04
    0.518400000000D+06-0.316649675369D-07-0.103661124009D+01 0.195577740669D-06
    0.986418769490D+00 0.299750000000D+03 0.884087601569D+00-0.813355308085D-08
   -0.377872882780D-09 0.100000000000D+01 0.219000000000D+04 0.000000000000D+00
    0.200000000000D+01 0.000000000000D+00 0.512227416039D-08 0.390000000000D+02
    0.511218000000D+06 0.400000000000D+01 0.000000000000D+00 0.000000000000D+00
 2 22  1  1  0  0  0.0-0.647393986583D-03-0.113686837722D-11 0.000000000000D+00
    0.410000000000D+02-0.142718750000D+03 0.455626121514D-08-0.453245129719D+00
   -0.748783349991D-05 0.206388905644D-01 0.423192977905D-05 0.515366817474D+04
    0.518400000000D+06-0.258907675743D-06-0.112496293255D+01 0.122934579849D-06
    0.964744088915D+00 0.303625000000D+03-0.146476911829D+01-0.868964767299D-08
   -0.262153776900D-09 0.100000000000D+01 0.219000000000D+04 0.000000000000D+00
    0.200000000000D+01 0.000000000000D+00-0.176951289177D-07 0.410000000000D+02
    0.512376000000D+06 0.400000000000D+01 0.000000000000D+00 0.000000000000D+00
)";

std::string write_temp(const std::string& name, const std::string& text) {
  return test::rbi_write_temp("rinex_nav_bad_" + name, "in.nav", text);
}

void expect_error(const std::string& name, const std::string& text, long line,
                  const std::string& what) {
  test::rbi_expect_error([](const std::string& p) { return read_rinex_nav(p); },
                         write_temp(name, text), name, line, what, false);
}

NavData read_text(const std::string& name, const std::string& text) {
  return read_rinex_nav(write_temp(name, text));
}

TEST(RinexNavBad, ValidSnippets) {
  const NavData n3 = read_text("valid3", kNav3);
  ASSERT_EQ(n3.ephemerides.size(), 3u);
  EXPECT_EQ(n3.skipped.at("glonass_records"), 1);
  EXPECT_EQ(n3.skipped.at("beidou_records"), 1);
  EXPECT_EQ(n3.ephemerides[1].message, NavMessage::kGalileoInav);
  EXPECT_EQ(n3.ephemerides[2].message, NavMessage::kGalileoFnav);
  EXPECT_EQ(n3.ephemerides[2].data_sources, 258);
  EXPECT_DOUBLE_EQ(n3.ephemerides[2].bgd_e5b_e1_s, 0.0);  // F/NAV carries no E5b BGD
  const NavData n2 = read_text("valid2", kNav2);
  ASSERT_EQ(n2.ephemerides.size(), 2u);
  EXPECT_EQ(n2.ephemerides[1].sat.to_string(), "G02");
}

TEST(RinexNavBad, HeaderProblems) {
  expect_error("empty", "", 1, "empty file");
  EXPECT_THROW(read_rinex_nav("/nonexistent/x.nav"), InputError);
  auto l = test::rbi_lines_of(kNav3);
  expect_error("cut_header", test::rbi_join({l.begin(), l.begin() + 6}), 6, "END OF HEADER");
  auto no_end = l;
  no_end.erase(no_end.begin() + 9);
  expect_error("no_end", test::rbi_join(no_end), 10, "missing END OF HEADER");
  auto v4 = l;
  v4[0].replace(0, 9, "     4.01");
  expect_error("v4", test::rbi_join(v4), 1, "unsupported");
  auto obs = l;
  obs[0][20] = 'O';
  expect_error("obs_type", test::rbi_join(obs), 1, "not a navigation file");
  auto iono = l;
  iono[2].replace(8, 3, "x62");
  expect_error("iono_letters", test::rbi_join(iono), 3, "IONOSPHERIC CORR");
  auto leap = test::rbi_lines_of(kNav2);
  leap[6].replace(4, 2, "1a");
  expect_error("leap_letters", test::rbi_join(leap), 7, "LEAP SECONDS");
}

TEST(RinexNavBad, RecordProblems) {
  auto l = test::rbi_lines_of(kNav3);
  auto letters = l;
  letters[12].replace(10, 3, "abc");  // G05 e
  expect_error("letters", test::rbi_join(letters), 13, "invalid number");
  auto dexp = test::rbi_lines_of(kNav2);
  dexp[9].replace(18, 1, "X");  // "0.390000000000X+02"
  expect_error("bad_exponent", test::rbi_join(dexp), 10, "invalid number");
  // A record with a line missing: the next record's first line is where a continuation should be.
  auto missing = l;
  missing.erase(missing.begin() + 15);
  expect_error("missing_line", test::rbi_join(missing), 18, "fewer lines");
  // The file ends inside the last record.
  expect_error("mid_record", test::rbi_join({l.begin(), l.end() - 2}), 45, "ends in the middle");
  auto sqrt_a = l;
  sqrt_a[12].replace(61, 19, " 0.000000000000E+00");
  expect_error("sqrt_a", test::rbi_join(sqrt_a), 11, "sqrt(A)");
  auto ecc = l;
  ecc[12].replace(23, 19, " 1.500000000000E+00");
  expect_error("ecc", test::rbi_join(ecc), 11, "eccentricity");
  auto epoch = l;
  epoch[10].replace(9, 2, "13");  // month 13
  expect_error("month", test::rbi_join(epoch), 11, "out of range");
  auto garbage = l;
  garbage.insert(garbage.begin() + 18, "*** garbage");
  expect_error("garbage", test::rbi_join(garbage), 19, "satellite id");
  auto r2 = test::rbi_lines_of(kNav2);
  r2[16].replace(0, 2, " x");
  expect_error("r2_prn", test::rbi_join(r2), 17, "satellite number");
  const auto r2ok = test::rbi_lines_of(kNav2);
  expect_error("r2_mid", test::rbi_join({r2ok.begin(), r2ok.end() - 3}), 22, "ends in the middle");
}

// Absurd toe seconds and week fields (found by mutation: a toe of 1e20 overflowed int week
// arithmetic while ephemerides were sorted, a week of -2147483649 overflowed the week unrolling)
// are refused at the line of the field, before any GpsTime is built from them.
TEST(RinexNavBad, ImplausibleToeAndWeek) {
  const auto l3 = test::rbi_lines_of(kNav3), l2 = test::rbi_lines_of(kNav2);
  // RINEX 3, G05 (lines 11-18): toe seconds on line 14 at column 5, week on line 16 at 43.
  for (const char* toe : {" 1.000000000000E+20", "1.000000000000E+308", "-1.000000000000E+00",
                          " 6.048010000000E+05"}) {
    auto t = l3;
    t[13].replace(4, 19, toe);
    expect_error(std::string("toe3_") + toe, test::rbi_join(t), 14, "toe");
  }
  // RINEX 2, G01 (lines 9-16): toe on line 12 at column 4, week on line 14 at column 42.
  // 1e309 does not fit a double: refused as an invalid number, on the same line.
  const std::pair<const char*, const char*> toe2[] = {{" 0.100000000000D+21", "toe 1e+20 s"},
                                                      {"0.100000000000D+309", "toe 1e+308 s"},
                                                      {"0.100000000000D+310", "invalid number"}};
  for (const auto& [toe, what] : toe2) {
    auto t = l2;
    t[11].replace(3, 19, toe);
    expect_error(std::string("toe2_") + toe, test::rbi_join(t), 12, what);
  }
  for (const char* week : {"-2.147483649000E+09", " 2.147483648000E+09", " 1.000000000000E+20",
                           "-1.000000000000E+00", " 2.320500000000E+03", " 2.322000000000E+03"}) {
    auto w = l3;
    w[15].replace(42, 19, week);
    expect_error(std::string("week3_") + week, test::rbi_join(w), 16, "week field");
  }
  auto w2 = l2;
  w2[13].replace(41, 19, "-0.214748364900D+10");
  expect_error("week2_neg", test::rbi_join(w2), 14, "week field");
  // A plausible week field that unrolls to a toe far from toc (week 2200 against toc 2320).
  auto far = l3;
  far[15].replace(42, 19, " 2.200000000000E+03");
  expect_error("week_far", test::rbi_join(far), 16, "more than a week from toc");
  // toe = 604800 s (the end of the week, allowed) with the week of toc - 1: the same instant as
  // the start of toc's week, within a week of toc.
  auto edge = l3;
  edge[13].replace(4, 19, " 6.048000000000E+05");
  edge[15].replace(42, 19, " 2.319000000000E+03");
  const NavData e = read_text("toe_edge", test::rbi_join(edge));
  EXPECT_EQ(e.ephemerides[0].toe.week, 2320);
  EXPECT_DOUBLE_EQ(e.ephemerides[0].toe.tow_s, 0.0);
}

TEST(RinexNavBad, CountedSkipsAndWeeks) {
  auto l = test::rbi_lines_of(kNav3);
  // An unknown system letter: skipped with its continuation lines, counted.
  auto unk = l;
  unk[18][0] = 'X';  // R01 -> X01
  const NavData n = read_text("unknown", test::rbi_join(unk));
  EXPECT_EQ(n.skipped.at("unknown_system_records"), 1);
  EXPECT_EQ(n.ephemerides.size(), 3u);
  // A RINEX 3.05 GLONASS record has 5 lines: still skipped whole.
  auto glo5 = l;
  glo5.insert(glo5.begin() + 22,
              "     0.000000000000E+00 0.000000000000E+00 0.000000000000E+00 0.000000000000E+00");
  EXPECT_EQ(read_text("glo5", test::rbi_join(glo5)).ephemerides.size(), 3u);
  // A Galileo week written as GST week (2320 - 1024) is moved to the GPS week.
  auto gst = l;
  gst[27].replace(42, 19, " 1.296000000000E+03");
  const NavData g = read_text("gst_week", test::rbi_join(gst));
  EXPECT_EQ(g.ephemerides[1].toe.week, 2320);
  // A GPS week written modulo 1024 (2320 mod 1024 = 272), as old receivers did.
  auto mod = l;
  mod[15].replace(42, 19, " 2.720000000000E+02");
  EXPECT_EQ(read_text("mod_week", test::rbi_join(mod)).ephemerides[0].toe.week, 2320);
  // Merge of the same file twice: every record once.
  const NavData a = read_text("merge", kNav3);
  const NavData m = merge_nav({a, a});
  EXPECT_EQ(m.ephemerides.size(), 3u);
  EXPECT_EQ(m.skipped.at("duplicate_records"), 3);
  EXPECT_EQ(m.skipped.at("glonass_records"), 2);
}

TEST(RinexNavBad, EveryPrefixAndRandomCorruption) {
  auto check = [](const std::string& name, const std::string& text) {
    const std::string path = write_temp(name, text);
    try {
      read_rinex_nav(path);
    } catch (const InputError&) {
    } catch (const std::exception& e) {
      ADD_FAILURE() << name << ": unexpected exception " << e.what();
    }
  };
  for (const std::string* snippet : {&kNav3, &kNav2}) {
    for (size_t n = 0; n < snippet->size(); n += 11)
      check("prefix", snippet->substr(0, n));
    std::mt19937 rng(7);
    const std::string alphabet = "0123456789 .-+DEXxGRC\n\r";
    for (int k = 0; k < 150; ++k) {
      std::string t = *snippet;
      for (int m = 0; m < 3; ++m)
        t[rng() % t.size()] = alphabet[rng() % alphabet.size()];
      check("mutate", t);
    }
  }
}

}  // namespace
}  // namespace plnav
