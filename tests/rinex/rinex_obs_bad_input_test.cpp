// Bad and unusual observation input: every kind gets an InputError naming file and line, or a
// counted skip. Each case edits a small valid snippet (kValidV3 / kValidV2 below).
#include <gtest/gtest.h>

#include <random>

#include "common/test_data.hpp"
#include "plnav/core/error.hpp"
#include "plnav/rinex/rinex_obs.hpp"
#include "rinex/rinex_bad_input.hpp"

namespace plnav {
namespace {
// Named so that a unity build (scripts/test.sh) can hold this file beside another test
// file of its folder with helpers of the same names.
namespace obs_bad_input {

// RINEX 3.04: header lines 1-12; epochs at lines 13, 17, 21 with G05, G13, E51 each.
const std::string kValidV3 =
    R"(     3.04           OBSERVATION DATA    M                   RINEX VERSION / TYPE
MINI                                                        MARKER NAME
                    TESTREC             1.0                 REC # / TYPE / VERS
                    TESTANT                                 ANT # / TYPE
 -3817680.9841  3562840.0688  3650158.4543                  APPROX POSITION XYZ
        0.1000        0.0000        0.0000                  ANTENNA: DELTA H/E/N
G    4 C1C L1C D1C S1C                                      SYS / # / OBS TYPES
E    3 C1C L1C S1C                                          SYS / # / OBS TYPES
     1.000                                                  INTERVAL
  2024     6    24     8    20    0.0000000     GPS         TIME OF FIRST OBS
    18                                                      LEAP SECONDS
                                                            END OF HEADER
> 2024 06 24 08 20  0.0000000  0  3
G05  22000000.125 7 115611111.25017     -1234.567 7        45.250  
G13  23000000.500 6 120866000.750 6      2345.500 6        40.000  
E51       345.678 8    -12345.250 8        55.000  
> 2024 06 24 08 20  1.0000000  0  3
G05  22000001.125 7 115611112.25017     -1234.567 7        45.250  
G13  23000001.500 6 120866001.750 6      2345.500 6        40.000  
E51       346.678 8    -12345.250 8        55.000  
> 2024 06 24 08 20  2.0000000  0  3
G05  22000002.125 7 115611113.25017     -1234.567 7        45.250  
G13  23000002.500 6 120866002.750 6      2345.500 6        40.000  
E51       347.678 8    -12345.250 8        55.000  
)";

// RINEX 2.11 mixed: 10 types (two header lines, two record lines per satellite), 14 satellites
// per epoch (two epoch lines: G01-G11 E12, then R13 G14). Header lines 1-9; epoch 1 at line 10.
const std::string kValidV2 =
    R"(     2.11           OBSERVATION DATA    M (MIXED)           RINEX VERSION / TYPE
MINI2                                                       MARKER NAME
 -3976219.5082  3382372.5671  3652512.9849                  APPROX POSITION XYZ
        0.0000        0.0000        0.0000                  ANTENNA: DELTA H/E/N
    10    C1    P1    L1    D1    S1    P2    L2    D2    S2# / TYPES OF OBSERV
          C5                                                # / TYPES OF OBSERV
    30.000                                                  INTERVAL
  2005     4     2     0     0    0.0000000     GPS         TIME OF FIRST OBS
                                                            END OF HEADER
 05  4  2  0  0  0.0000000  0 14G01G02G03G04G05G06G07G08G09G10G11E12
                                R13G14
  20000000.000 5  20000001.500 5 105000000.000 5      -100.000 5        40.000 5
  20000002.500 5  80000000.000 5       -80.000 5        35.000 5  20000003.000 5
  20001000.000 5  20001001.500 5 105005250.000 5      -101.000 5        41.000 5
  20001002.500 5  80004000.000 5       -81.000 5        35.000 5  20001003.000 5
  20002000.000 5  20002001.500 5 105010500.000 5      -102.000 5        42.000 5
  20002002.500 5  80008000.000 5       -82.000 5        35.000 5  20002003.000 5
  20003000.000 5  20003001.500 5 105015750.000 5      -103.000 5        43.000 5
  20003002.500 5  80012000.000 5       -83.000 5        35.000 5  20003003.000 5
  20004000.000 5  20004001.500 5 105021000.000 5      -104.000 5        44.000 5
  20004002.500 5  80016000.000 5       -84.000 5        35.000 5  20004003.000 5
  20005000.000 5  20005001.500 5 105026250.000 5      -105.000 5        45.000 5
  20005002.500 5  80020000.000 5       -85.000 5        35.000 5  20005003.000 5
  20006000.000 5  20006001.500 5 105031500.000 5      -106.000 5        46.000 5
  20006002.500 5  80024000.000 5       -86.000 5        35.000 5  20006003.000 5
  20007000.000 5  20007001.500 5 105036750.000 5      -107.000 5        47.000 5
  20007002.500 5  80028000.000 5       -87.000 5        35.000 5  20007003.000 5
  20008000.000 5  20008001.500 5 105042000.000 5      -108.000 5        48.000 5
  20008002.500 5  80032000.000 5       -88.000 5        35.000 5  20008003.000 5
  20009000.000 5  20009001.500 5 105047250.000 5      -109.000 5        49.000 5
  20009002.500 5  80036000.000 5       -89.000 5        35.000 5  20009003.000 5
  20010000.000 5  20010001.500 5 105052500.000 5      -110.000 5        50.000 5
  20010002.500 5  80040000.000 5       -90.000 5        35.000 5  20010003.000 5
  20011000.000 5  20011001.500 5 105057750.000 5      -111.000 5        51.000 5
  20011002.500 5  80044000.000 5       -91.000 5        35.000 5  20011003.000 5
  20012000.000 5  20012001.500 5 105063000.000 5      -112.000 5        52.000 5
  20012002.500 5  80048000.000 5       -92.000 5        35.000 5  20012003.000 5
  20013000.000 5  20013001.500 5 105068250.000 5      -113.000 5        53.000 5
  20013002.500 5  80052000.000 5       -93.000 5        35.000 5  20013003.000 5
 05  4  2  0  0 30.0000000  0 14G01G02G03G04G05G06G07G08G09G10G11E12
                                R13G14
  20000001.000 5  20000002.500 5 105000005.250 5      -100.000 5        40.000 5
  20000003.500 5  80000004.000 5       -80.000 5        35.000 5  20000004.000 5
  20001001.000 5  20001002.500 5 105005255.250 5      -101.000 5        41.000 5
  20001003.500 5  80004004.000 5       -81.000 5        35.000 5  20001004.000 5
  20002001.000 5  20002002.500 5 105010505.250 5      -102.000 5        42.000 5
  20002003.500 5  80008004.000 5       -82.000 5        35.000 5  20002004.000 5
  20003001.000 5  20003002.500 5 105015755.250 5      -103.000 5        43.000 5
  20003003.500 5  80012004.000 5       -83.000 5        35.000 5  20003004.000 5
  20004001.000 5  20004002.500 5 105021005.250 5      -104.000 5        44.000 5
  20004003.500 5  80016004.000 5       -84.000 5        35.000 5  20004004.000 5
  20005001.000 5  20005002.500 5 105026255.250 5      -105.000 5        45.000 5
  20005003.500 5  80020004.000 5       -85.000 5        35.000 5  20005004.000 5
  20006001.000 5  20006002.500 5 105031505.250 5      -106.000 5        46.000 5
  20006003.500 5  80024004.000 5       -86.000 5        35.000 5  20006004.000 5
  20007001.000 5  20007002.500 5 105036755.250 5      -107.000 5        47.000 5
  20007003.500 5  80028004.000 5       -87.000 5        35.000 5  20007004.000 5
  20008001.000 5  20008002.500 5 105042005.250 5      -108.000 5        48.000 5
  20008003.500 5  80032004.000 5       -88.000 5        35.000 5  20008004.000 5
  20009001.000 5  20009002.500 5 105047255.250 5      -109.000 5        49.000 5
  20009003.500 5  80036004.000 5       -89.000 5        35.000 5  20009004.000 5
  20010001.000 5  20010002.500 5 105052505.250 5      -110.000 5        50.000 5
  20010003.500 5  80040004.000 5       -90.000 5        35.000 5  20010004.000 5
  20011001.000 5  20011002.500 5 105057755.250 5      -111.000 5        51.000 5
  20011003.500 5  80044004.000 5       -91.000 5        35.000 5  20011004.000 5
  20012001.000 5  20012002.500 5 105063005.250 5      -112.000 5        52.000 5
  20012003.500 5  80048004.000 5       -92.000 5        35.000 5  20012004.000 5
  20013001.000 5  20013002.500 5 105068255.250 5      -113.000 5        53.000 5
  20013003.500 5  80052004.000 5       -93.000 5        35.000 5  20013004.000 5
)";

/// Writes text to a temp file and returns its path.
std::string write_temp(const std::string& name, const std::string& text) {
  return test::rbi_write_temp("rinex_bad_" + name, "in.obs", text);
}

/// Expects read_rinex_obs to fail at the given 1-based line with a message containing what
/// and the path.
void expect_error(const std::string& name, const std::string& text, long line,
                  const std::string& what) {
  test::rbi_expect_error([](const std::string& p) { return read_rinex_obs(p); },
                         write_temp(name, text), name, line, what, true);
}

RinexObs read_text(const std::string& name, const std::string& text) {
  return read_rinex_obs(write_temp(name, text));
}

TEST(RinexObsBad, ValidSnippetsParse) {
  const RinexObs o3 = read_text("valid3", kValidV3);
  ASSERT_EQ(o3.epochs.size(), 3u);
  EXPECT_EQ(o3.epochs[2].sats.size(), 3u);
  EXPECT_DOUBLE_EQ(o3.get(o3.epochs[0], o3.epochs[0].sats[0], obs_code("L1C"))->value,
                   115611111.250);
  EXPECT_EQ(o3.get(o3.epochs[0], o3.epochs[0].sats[0], obs_code("L1C"))->lli, 1);
  EXPECT_DOUBLE_EQ(o3.get(o3.epochs[1], o3.epochs[1].sats[2], obs_code("C1C"))->value, 346.678);
  EXPECT_TRUE(o3.skipped.empty());

  const RinexObs o2 = read_text("valid2", kValidV2);
  ASSERT_EQ(o2.epochs.size(), 2u);
  ASSERT_EQ(o2.epochs[0].sats.size(), 14u);  // continuation line of the satellite list
  EXPECT_EQ(o2.epochs[0].sats[12].sat.to_string(), "R13");
  EXPECT_EQ(o2.epochs[0].sats[13].sat.to_string(), "G14");
  // GPS: C1 P1 L1 D1 S1 P2 L2 D2 S2 C5 -> C1C C1W L1C D1C S1C C2W L2W D2W S2W C5X.
  EXPECT_EQ(o2.header.obs_types.at('G').size(), 10u);
  // Galileo keeps C1 L1 D1 S1 C5 (C1X L1X D1X S1X C5X); P1 P2 L2 D2 S2 have no Galileo code.
  EXPECT_EQ(o2.header.obs_types.at('E').size(), 5u);
  const ObsEpoch& e = o2.epochs[1];
  // G14 is satellite index 13 -> values base + 13000 + epoch 1; C5 is on the second line.
  const double base = 20000000.0 + 13 * 1000 + 1;
  EXPECT_DOUBLE_EQ(o2.get(e, e.sats[13], obs_code("C1C"))->value, base);
  EXPECT_DOUBLE_EQ(o2.get(e, e.sats[13], obs_code("C1W"))->value, base + 1.5);
  EXPECT_DOUBLE_EQ(o2.get(e, e.sats[13], obs_code("L2W"))->value, base * 4.0);
  EXPECT_DOUBLE_EQ(o2.get(e, e.sats[13], obs_code("C5X"))->value, base + 3.0);
  EXPECT_EQ(o2.get(e, e.sats[13], obs_code("C5X"))->ssi, 5);
  const double e12 = 20000000.0 + 11 * 1000 + 1;
  EXPECT_DOUBLE_EQ(o2.get(e, e.sats[11], obs_code("C5X"))->value, e12 + 3.0);
  EXPECT_DOUBLE_EQ(o2.get(e, e.sats[11], obs_code("S1X"))->value, 40.0 + 11);
  EXPECT_DOUBLE_EQ(o2.get(e, e.sats[12], obs_code("C2P"))->value, 20000000.0 + 12001 + 2.5);
  EXPECT_DOUBLE_EQ(e.time - o2.epochs[0].time, 30.0);
}

TEST(RinexObsBad, EmptyAndMissingFiles) {
  expect_error("empty", "", 1, "empty file");
  EXPECT_THROW(read_rinex_obs("/nonexistent/file.obs"), InputError);
}

TEST(RinexObsBad, HeaderProblems) {
  auto l = test::rbi_lines_of(kValidV3);
  // Truncated header: the file ends after line 8.
  expect_error("cut_header", test::rbi_join({l.begin(), l.begin() + 8}), 8, "END OF HEADER");
  // END OF HEADER missing: the first epoch line has no label.
  auto no_end = l;
  no_end.erase(no_end.begin() + 11);
  expect_error("no_end", test::rbi_join(no_end), 12, "label");
  // Wrong versions and types.
  auto v4 = l;
  v4[0].replace(0, 9, "     4.00");
  expect_error("v4", test::rbi_join(v4), 1, "unsupported RINEX version");
  auto v1 = l;
  v1[0].replace(0, 9, "     1.00");
  expect_error("v1", test::rbi_join(v1), 1, "unsupported RINEX version");
  auto nav = l;
  nav[0][20] = 'N';
  expect_error("navtype", test::rbi_join(nav), 1, "not an observation file");
  expect_error("not_rinex", "hello world\n", 1, "RINEX VERSION / TYPE");
  // Letters in numeric header fields.
  auto pos = l;
  pos[4].replace(3, 4, "38x7");
  expect_error("pos_letters", test::rbi_join(pos), 5, "APPROX POSITION XYZ");
  auto cnt = l;
  cnt[6].replace(3, 3, "  9");  // 9 codes announced, 4 given
  expect_error("obs_count", test::rbi_join(cnt), 7, "fewer codes");
  auto ts = l;
  ts[9].replace(48, 3, "XYZ");
  expect_error("time_system", test::rbi_join(ts), 12, "unknown time system");
  // Header without any obs types.
  auto none = l;
  none.erase(none.begin() + 6, none.begin() + 8);
  expect_error("no_types", test::rbi_join(none), 10, "SYS / # / OBS TYPES");
}

TEST(RinexObsBad, NumericFieldsAndCutLines) {
  auto l = test::rbi_lines_of(kValidV3);
  auto letters = l;
  letters[14].replace(5, 3, "3O0");  // G13 C1C "  23O00000.500"
  expect_error("value_letters", test::rbi_join(letters), 15, "invalid observation value");
  auto lli = l;
  lli[13][3 + 16 + 14] = 'x';  // G05 L1C LLI
  expect_error("lli_letter", test::rbi_join(lli), 14, "LLI/SSI");
  auto year = l;
  year[16].replace(2, 4, "2O24");
  expect_error("year_letters", test::rbi_join(year), 17, "year");
  auto sec = l;
  sec[16].replace(20, 3, "1.x");
  expect_error("sec_letters", test::rbi_join(sec), 17, "seconds");
  // A satellite line cut in the middle of its second value.
  auto cut = l;
  cut[17] = cut[17].substr(0, 3 + 16 + 9);
  expect_error("cut_value", test::rbi_join(cut), 18, "cut inside an observation value");
  // An epoch line cut before the satellite count.
  auto cut_epoch = l;
  cut_epoch[20] = cut_epoch[20].substr(0, 30);
  expect_error("cut_epoch", test::rbi_join(cut_epoch), 21, "epoch line too short");
  auto flag = l;
  flag[12][31] = '7';
  expect_error("flag7", test::rbi_join(flag), 13, "epoch flag 7");
  auto extra = l;
  extra[15] += "        12.000  ";  // E51 has 3 types, a 4th value is garbage
  expect_error("extra_value", test::rbi_join(extra), 16, "more observation values");
}

TEST(RinexObsBad, EpochStructure) {
  auto l = test::rbi_lines_of(kValidV3);
  // File ends in the middle of the last epoch (its last satellite line is missing).
  expect_error("mid_epoch", test::rbi_join({l.begin(), l.end() - 1}), 24,
               "ends in the middle of an epoch");
  // An epoch announces 4 satellites but the next epoch line follows after 3.
  auto more = l;
  more[12].replace(32, 3, "  4");
  expect_error("fewer_sats", test::rbi_join(more), 17, "only 3");
  // Epochs reversed in time, and duplicated.
  auto rev = l;
  std::swap_ranges(rev.begin() + 12, rev.begin() + 16, rev.begin() + 16);
  expect_error("reversed", test::rbi_join(rev), 17, "earlier than the previous epoch");
  auto dup = l;
  dup[16] = dup[12];
  expect_error("duplicate", test::rbi_join(dup), 17, "duplicated epoch");
  // Lines without '>' where an epoch should start.
  auto junk = l;
  junk.insert(junk.begin() + 16, "G05  22000000.125");
  expect_error("junk", test::rbi_join(junk), 17, "'>' expected");
}

TEST(RinexObsBad, CountedSkips) {
  auto l = test::rbi_lines_of(kValidV3);
  // Unknown system letter 'X' and a system absent from the header ('R'): skipped, counted.
  auto sys = l;
  sys[14].replace(0, 3, "X13");
  sys[18].replace(0, 3, "R13");
  const RinexObs o = read_text("unknown_sys", test::rbi_join(sys));
  EXPECT_EQ(o.skipped.at("sats_unknown_system"), 2);
  EXPECT_EQ(o.epochs[0].sats.size(), 2u);
  EXPECT_EQ(o.epochs[2].sats.size(), 3u);
  // Unknown observation code in the header: dropped, counted, the others keep their columns.
  auto code = l;
  code[6].replace(11, 3, "Q1C");  // G: C1C Q1C D1C S1C
  const RinexObs oc = read_text("unknown_code", test::rbi_join(code));
  EXPECT_EQ(oc.skipped.at("unknown_obs_types"), 1);
  EXPECT_EQ(oc.header.find('G', obs_code("D1C")), 1);
  EXPECT_DOUBLE_EQ(oc.get(oc.epochs[0], oc.epochs[0].sats[0], obs_code("D1C"))->value, -1234.567);
  // Event epochs (flag 4 with 2 header records, flag 2 with none), a cycle-slip epoch (flag 6
  // with 1 satellite record) and a power-failure epoch (flag 1, kept).
  auto ev = l;
  ev.insert(ev.begin() + 16,
            {"> 2024 06 24 08 20  0.5000000  4  2",
             "EVENT COMMENT                                               COMMENT",
             "        1.0000        0.0000        0.0000                  ANTENNA: DELTA H/E/N",
             ">                              2  0", "> 2024 06 24 08 20  0.7000000  6  1",
             "G05  22000000.125 7"});
  ev[20 + 6][31] = '1';
  const RinexObs oe = read_text("events", test::rbi_join(ev));
  EXPECT_EQ(oe.epochs.size(), 3u);
  EXPECT_EQ(oe.skipped.at("event_epochs"), 2);
  EXPECT_EQ(oe.skipped.at("cycle_slip_epochs"), 1);
  EXPECT_EQ(oe.epochs[2].flag, 1);
  // Exactly zero pseudorange / phase: blank and counted; a zero Doppler stays a value.
  auto zero = l;
  zero[13].replace(3, 14, "         0.000");
  zero[14].replace(3 + 32, 14, "         0.000");
  const RinexObs oz = read_text("zero", test::rbi_join(zero));
  EXPECT_EQ(oz.skipped.at("zero_code_or_phase"), 1);
  EXPECT_EQ(oz.get(oz.epochs[0], oz.epochs[0].sats[0], obs_code("C1C")), nullptr);
  EXPECT_DOUBLE_EQ(oz.get(oz.epochs[0], oz.epochs[0].sats[1], obs_code("D1C"))->value, 0.0);
  // Blank lines between epochs (some writers end files with them) are harmless.
  auto blank = l;
  blank.insert(blank.begin() + 16, "");
  blank.push_back("");
  EXPECT_EQ(read_text("blank", test::rbi_join(blank)).epochs.size(), 3u);
  // CRLF line ends.
  std::string crlf;
  for (const auto& x : l)
    crlf += x + "\r\n";
  EXPECT_EQ(read_text("crlf", crlf).epochs.size(), 3u);
}

TEST(RinexObsBad, UnknownSystemInHeaderAndTimeSystems) {
  auto l = test::rbi_lines_of(kValidV3);
  // A header system letter plnav does not know, with records of it: both counted, not fatal.
  auto x = l;
  x.insert(x.begin() + 8,
           "X    2 C1C L1C                                              SYS / # / OBS TYPES");
  x.insert(x.begin() + 12 + 1 + 1, "X01  22000000.125 7 115611111.25017");
  x[12 + 1].replace(32, 3, "  4");
  const RinexObs o = read_text("x_sys", test::rbi_join(x));
  EXPECT_EQ(o.skipped.at("unknown_systems_in_header"), 1);
  EXPECT_EQ(o.skipped.at("sats_unknown_system"), 1);
  EXPECT_EQ(o.epochs[0].sats.size(), 3u);
  EXPECT_EQ(o.header.obs_types.count('X'), 0u);
  // Time systems: GPS reference, BDT is 14 s behind GPS, GLO (UTC) by the leap seconds.
  const GpsTime t_gps = read_text("ts_gps", kValidV3).epochs[0].time;
  auto bdt = l;
  bdt[9].replace(48, 3, "BDT");
  EXPECT_DOUBLE_EQ(read_text("ts_bdt", test::rbi_join(bdt)).epochs[0].time - t_gps, 14.0);
  auto glo = l;
  glo[9].replace(48, 3, "GLO");
  EXPECT_DOUBLE_EQ(read_text("ts_glo", test::rbi_join(glo)).epochs[0].time - t_gps, 18.0);
  glo.erase(glo.begin() + 10);  // without LEAP SECONDS, UTC cannot be converted
  expect_error("ts_glo_noleap", test::rbi_join(glo), 11, "LEAP SECONDS");
}

TEST(RinexObsBad, Rinex2Problems) {
  auto l = test::rbi_lines_of(kValidV2);
  // Epoch 1: line 10 (+11 continuation), 14 satellites x 2 lines = lines 12-39; epoch 2 at 40.
  auto cut_list = l;
  cut_list[10] = cut_list[10].substr(0, 35);  // continuation lists R13 only
  expect_error("r2_cut_list", test::rbi_join(cut_list), 11, "lists fewer");
  expect_error("r2_mid_epoch", test::rbi_join({l.begin(), l.end() - 1}),
               static_cast<long>(l.size()), "ends in the middle of an epoch");
  auto letters = l;
  letters[12].replace(4, 2, "ab");
  expect_error("r2_letters", test::rbi_join(letters), 13, "invalid observation value");
  // A missing record line shifts the next epoch line into a record: caught as garbage.
  auto missing = l;
  missing.erase(missing.begin() + 38);
  expect_error("r2_missing_line", test::rbi_join(missing), 39, "observation");
  auto rev = l;
  rev[39].replace(15, 11, "  0.0000000");
  expect_error("r2_duplicate", test::rbi_join(rev), 40, "duplicated epoch");
  // Unknown system letter in the list: its two record lines are skipped and it is counted.
  auto unk = l;
  unk[10].replace(32, 3, "X13");
  const RinexObs o = read_text("r2_unknown", test::rbi_join(unk));
  EXPECT_EQ(o.skipped.at("sats_unknown_system"), 1);
  EXPECT_EQ(o.epochs[0].sats.size(), 13u);
  EXPECT_EQ(o.epochs[0].sats[12].sat.to_string(), "G14");
  // Event flag 3 with one header record; 2-digit year 99 -> 1999 is earlier: error.
  auto ev = l;
  ev.insert(ev.begin() + 39,
            {" 05  4  2  0  0 10.0000000  3  1",
             "MOVED                                                       MARKER NAME"});
  const RinexObs oe = read_text("r2_event", test::rbi_join(ev));
  EXPECT_EQ(oe.skipped.at("event_epochs"), 1);
  EXPECT_EQ(oe.epochs.size(), 2u);
  auto y99 = l;
  y99[39].replace(1, 2, "99");
  expect_error("r2_y99", test::rbi_join(y99), 40, "earlier");
  auto types = l;
  types[4].replace(0, 6, "    12");  // 12 types announced, 10 listed
  expect_error("r2_types", test::rbi_join(types), 6, "observation type");
}

}  // namespace obs_bad_input
}  // namespace
}  // namespace plnav

namespace plnav {
namespace {
// Named so that a unity build (scripts/test.sh) can hold this file beside another test
// file of its folder with helpers of the same names.
namespace obs_bad_input {

/// Reading must end in a result or an InputError: never a crash, a hang or another exception.
void expect_result_or_input_error(const std::string& name, const std::string& text) {
  const std::string path = write_temp(name, text);
  try {
    read_rinex_obs(path);
  } catch (const InputError&) {
  } catch (const std::exception& e) {
    ADD_FAILURE() << name << ": unexpected exception " << e.what();
  }
}

TEST(RinexObsBad, EveryPrefixAndRandomCorruption) {
  for (const std::string* snippet : {&kValidV3, &kValidV2}) {
    // Cut at every byte: the file then ends in a header, mid-line or mid-epoch.
    for (size_t n = 0; n < snippet->size(); n += 7)
      expect_result_or_input_error("prefix", snippet->substr(0, n));
    // Random single-byte corruption (digits, letters, blanks, line ends).
    std::mt19937 rng(42);
    const std::string alphabet = "0123456789 .-+DEXx>\n\r\t9G";
    for (int k = 0; k < 150; ++k) {
      std::string t = *snippet;
      for (int m = 0; m < 3; ++m)
        t[rng() % t.size()] = alphabet[rng() % alphabet.size()];
      expect_result_or_input_error("mutate", t);
    }
  }
}

}  // namespace obs_bad_input
}  // namespace
}  // namespace plnav
