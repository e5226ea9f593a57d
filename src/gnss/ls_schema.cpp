// The one declaration of the LS options (include/plnav/gnss/ls_schema.hpp).
#include "plnav/gnss/ls_schema.hpp"

#include <array>
#include <utility>

#include "plnav/core/error.hpp"
#include "plnav/core/limits.hpp"
#include "plnav/core/sat_id.hpp"
#include "plnav/gnss/atmosphere.hpp"

namespace plnav {

namespace {

using schema::Custom;

/// An LS key and its `plnav ls` option name, where that is not `--` + the key's.
constexpr std::array<std::pair<std::string_view, std::string_view>, 6> kLsCliAliases = {{
    {"elevation_mask_deg", "--elev-mask"},
    {"sat_sigma_a_m", "--sigma-a"},
    {"sat_sigma_b_m", "--sigma-b"},
    {"pl_sigma_m", "--pl-sigma"},
    {"chi2_false_alarm", "--chi2-pfa"},
    {"estimate_pl_bias", "--pl-bias"},
}};

}  // namespace

std::string ls_cli_name(std::string_view key) {
  for (const auto& [k, cli] : kLsCliAliases)
    if (k == key) return std::string(cli);
  if (key == "smoothing_epochs") return "--smooth";
  std::string s = "--" + std::string(key);
  for (char& c : s)
    if (c == '_') c = '-';
  return s;
}

void set_class_defaults(LsKeys& k, const ReceiverPairDefaults& d) {
  k.sat_sigma_a_m = d.sat_sigma_a_m;
  k.sat_sigma_b_m = d.sat_sigma_b_m;
  k.pl_sigma_m = d.pl_sigma_m;
}

void ls_selection_keys(schema::Visitor& v, LsKeys& k) {
  v.custom("code", {"", "`C1C`, or codes joined by commas",
                    "pseudorange code(s) by preference, "
                    "e.g. `C1C,C1X` (per system the first one the header has)",
                    [&k](const yaml::Reader& r, const YAML::Node&, const YAML::Node& n) {
                      k.code = r.string(n, "code");
                      try {  // checked here, so the message names the key and its line
                        (void)parse_code_list(k.code, r.path_of("code"));
                      } catch (const InputError& e) {
                        r.fail(n, e.what());
                      }
                    },
                    [&k] { return std::optional<YAML::Node>(YAML::Node(k.code)); }});
  v.integer("max_gps", k.max_gps, 0, 32, "", "N highest GPS satellites (0 = all above the mask)");
  v.number("elevation_mask_deg", k.elevation_mask_deg,
           yaml::between(limits::kMinElevationMask_deg, limits::kMaxElevationMask_deg), "deg",
           "satellite elevation mask (not applied to PLs): `kDefaultElevationMaskDeg`, RTKLIB "
           "rnx2rtkp's 15°; the range is the simulator's and planner's (docs/limits.md)");
}

void ls_weighting_keys(schema::Visitor& v, LsKeys& k) {
  // 0 (one term off) or a plausible range sigma (limits.hpp): 1e-300 overflowed the weights.
  const yaml::Range sigma = yaml::zero_or(limits::kMinRangeSigma_m, limits::kMaxPseudorangeSigma_m);
  v.number("sat_sigma_a_m", k.sat_sigma_a_m, sigma, "m",
           "satellite weighting (undifferenced), sigma² = a² + b²/sin²(el); default the "
           "receiver class pair's (docs/ls.md \"Receiver classes\")");
  v.number("sat_sigma_b_m", k.sat_sigma_b_m, sigma, "m",
           "likewise (a and b not both 0); default the class pair's");
  v.number("pl_sigma_m", k.pl_sigma_m,
           yaml::between(limits::kMinRangeSigma_m, limits::kMaxPseudorangeSigma_m), "m",
           "PL range sigma unless the PL config sets one; default the class pair's");
  v.custom("iono_coeffs",
           {"s, s/semicircle, ...",
            "8 numbers a0..a3, b0..b3 (IS-GPS-200 units): a list, or one text joined by commas",
            "Klobuchar coefficients instead of the nav header's ION ALPHA/BETA (a nav file "
            "without them); e.g. RTKLIB's default set (docs/ls.md)",
            [&k](const yaml::Reader& r, const YAML::Node&, const YAML::Node& n) {
              const std::string what = r.path_of("iono_coeffs");
              try {
                if (n.IsSequence()) {
                  const Eigen::VectorXd c = r.numbers(n, 8, "iono_coeffs");
                  k.iono_coeffs = klobuchar_from_values({c.data(), c.data() + c.size()});
                } else {
                  k.iono_coeffs = parse_klobuchar(r.string(n, "iono_coeffs"), what);
                }
              } catch (const InputError& e) {
                const std::string m = e.what();
                r.fail(n, m.rfind(what, 0) == 0 ? m : what + ": " + m);
              }
            },
            [&k]() -> std::optional<YAML::Node> {
              if (!k.iono_coeffs.valid) return std::nullopt;
              YAML::Node list(YAML::NodeType::Sequence);
              for (double a : k.iono_coeffs.alpha)
                list.push_back(schema::number_node(a));
              for (double b : k.iono_coeffs.beta)
                list.push_back(schema::number_node(b));
              list.SetStyle(YAML::EmitterStyle::Flow);
              return list;
            },
            "the nav header's"});
}

void ls_run_keys(schema::Visitor& v, LsKeys& k) {
  v.custom("systems", {"", "RINEX letters, e.g. `G`, `GE`", "satellite systems to use",
                       [&k](const yaml::Reader& r, const YAML::Node&, const YAML::Node& n) {
                         const std::string s = r.string(n, "systems");
                         if (s.empty())
                           r.fail_key(n, "systems", "must be RINEX letters, e.g. G or GE");
                         for (char c : s)
                           if (!system_from_letter(c))
                             r.fail_key(n, "systems", std::string("unknown letter '") + c + "'");
                         k.systems = s;
                       },
                       [&k] { return std::optional<YAML::Node>(YAML::Node(k.systems)); }});
  v.choice("chi2", k.chi2,
           {{"off", Chi2Mode::kOff}, {"flag", Chi2Mode::kFlag}, {"reject", Chi2Mode::kReject}},
           "residual χ² test: `flag` keeps a failing epoch's position (status chi2_flagged), "
           "`reject` drops it, `off` skips the test");
  v.number("chi2_false_alarm", k.chi2_false_alarm, yaml::positive(0.5), "",
           "false-alarm probability of the χ² test (above 0.5 the test flags most good epochs)");
  v.boolean("estimate_pl_bias", k.estimate_pl_bias,
            "estimate a GPS–PL bias: SPP, the clock of unsynchronised PLs; single differences, "
            "where the PL clock cancels, a rover/base receiver hardware-delay difference between "
            "the GPS and the PL channels");
  v.integer("smoothing_epochs", k.smoothing_epochs, 0, 100000, "epochs",
            "carrier smoothing of the code (Hatch filter) over N epochs; 0 = off");
}

void apply_ls_keys(const LsKeys& k, LsRunOptions& o, const std::string& what) {
  o.codes = parse_code_list(k.code, what);
  o.selection.max_gps = k.max_gps;
  o.selection.elev_mask_rad = k.elevation_mask_deg * kDegToRad;
  o.selection.systems = k.systems;
  o.ls.sat_sigma_a_m = k.sat_sigma_a_m;
  o.ls.sat_sigma_b_m = k.sat_sigma_b_m;
  o.ls.pl_sigma_m = k.pl_sigma_m;
  o.ls.chi2_mode = k.chi2;
  o.ls.chi2_false_alarm = k.chi2_false_alarm;
  o.estimate_pl_bias = k.estimate_pl_bias;
  o.smoothing_epochs = k.smoothing_epochs;
  o.klobuchar_override = k.iono_coeffs;
}

std::string ls_keys_markdown() {
  schema::Catalogue cat;
  LsKeys k;
  ls_schema(cat, k);
  return cat.markdown([](const std::string&) { return true; });
}

}  // namespace plnav
