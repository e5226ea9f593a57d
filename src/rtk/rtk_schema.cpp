// The one declaration of the `plnav rtk` options (include/plnav/rtk/rtk_schema.hpp).
#include "plnav/rtk/rtk_schema.hpp"

#include <fmt/format.h>

#include "plnav/core/constants.hpp"
#include "plnav/core/error.hpp"
#include "plnav/core/limits.hpp"
#include "plnav/core/yaml_reader.hpp"
#include "plnav/gnss/selection.hpp"

namespace plnav::rtk {
namespace {

using yaml::between;
using yaml::nonneg;

double rtks_rad_of_deg(double deg) {
  return deg * kDegToRad;
}
double rtks_deg_of_rad(double rad) {
  return rad * kRadToDeg;
}
// Degrees documented, radians stored; the stored range is RtkOptions::validate()'s [0, π/2].
const schema::Scale kRtksDeg = {rtks_rad_of_deg, rtks_deg_of_rad, between(0.0, 0.5 * kPi)};

// The run-level keys: how the rows are chosen and what the filter does with them.
void rtks_run_keys(schema::Visitor& v, RtkConfig& c) {
  v.choice("mode", c.rtk.mode, {{"kinematic", Mode::kKinematic}, {"static", Mode::kStatic}},
           "`kinematic`: a new position every epoch (no motion model); `static`: one position "
           "for the whole run");
  v.choice("ar", c.rtk.ar,
           {{"off", ArMode::kOff},
            {"continuous", ArMode::kContinuous},
            {"instantaneous", ArMode::kInstantaneous},
            {"fix-and-hold", ArMode::kFixAndHold}},
           "integer ambiguity resolution: `off` (float only), `continuous` (fix every epoch "
           "from the float filter), `instantaneous` (single-epoch ambiguities), `fix-and-hold` "
           "(continuous, then the fixed ambiguities fed back); RTKLIB's pos2-armode");
  v.integer("nfreq", c.nfreq, 1, 3, "",
            "frequency bands: 1 = L1/E1, 2 = + L2 (GPS, QZSS) / E5b (Galileo), 3 = + L5/E5a "
            "(codes per band: docs/rtk.md \"Measurements\")");
  v.custom("pls", {"", "`all`, `none`, or ids joined by commas",
                   "pseudolites of the PL config to use (`PL01,PL02`)",
                   [&c](const yaml::Reader& r, const YAML::Node&, const YAML::Node& n) {
                     const std::string s = r.text(n, "pls");
                     SelectionOptions check;
                     try {
                       parse_pl_selection(s, check);
                     } catch (const InputError& e) {
                       r.fail_key(n, "pls", e.what());
                     }
                     c.pls = s;
                   },
                   [&c] { return std::optional<YAML::Node>(YAML::Node(c.pls)); }});
}

// RtkOptions' ambiguity-resolution keys (ranges: RtkOptions::validate()).
void rtks_ar_keys(schema::Visitor& v, RtkOptions& o) {
  v.number("ratio_threshold", o.ratio_threshold, between(1.0, 1e3), "",
           "ratio test: second-best / best squared residual norm of LAMBDA at least this to "
           "accept a fix (RTKLIB's pos2-arthres 3)");
  v.number("min_success_rate", o.min_success_rate, between(0.0, 1.0), "",
           "also require LAMBDA's bootstrap success rate (from the float covariance) at least "
           "this to accept a fix; 0 = off");
  v.number("partial_min_success_rate", o.partial_min_success_rate, between(0.0, 1.0), "",
           "the same bootstrap success-rate test for a partial fix (a subset, after the full "
           "set failed), where a wrong set passes the ratio test most easily; 0 = off");
  v.boolean("success_rate_lookback", o.success_rate_lookback,
            "post-processing: an epoch whose set passed the ratio test and the validation but "
            "not a success-rate test is fixed when the next fixed epoch holds all its DD "
            "integers (same arcs); applied backwards from fixes that pass every test");
  v.boolean("partial_fixing", o.partial_fixing,
            "when the full set fails the ratio test, drop ambiguities (lowest elevation first) "
            "and try again while min_fix_ambiguities remain");
  v.integer("min_fix_ambiguities", o.min_fix_ambiguities, 1, 200, "",
            "fewest double-differenced ambiguities a fix may hold");
  v.integer("min_lock_epochs", o.min_lock_epochs, 1, 100000, "epochs",
            "an arc enters ambiguity resolution after this many epochs in lock (RTKLIB's "
            "pos2-arlockcnt); 1 = at once");
  v.integer("fix_confirm_epochs", o.fix_confirm_epochs, 1, 1000, "epochs",
            "a fix is reported (Q = 1) once sets agreeing on every common DD integer were "
            "accepted this many epochs in a row; earlier epochs stay float");
  v.scaled("min_fix_elevation_deg", o.min_fix_elevation_rad, kRtksDeg, between(0.0, 90.0), "deg",
           "satellites below this elevation are used float but not fixed");
  v.integer("hold_min_fix_epochs", o.hold_min_fix_epochs, 1, 100000, "epochs",
            "fix-and-hold: fixed epochs before the ambiguities are held");
  v.number("hold_sigma_cyc", o.hold_sigma_cyc, between(1e-6, 10.0), "cycles",
           "fix-and-hold: sigma of the held-ambiguity pseudo-observation");
}

// RtkOptions' measurement and process-noise keys.
void rtks_filter_keys(schema::Visitor& v, RtkOptions& o) {
  v.number("phase_sigma_a_m", o.phase_sigma_a_m, nonneg(1.0), "m",
           "undifferenced phase sigma, σ² = a² + b²/sin²(el) (RTKLIB's 0.003)");
  v.number("phase_sigma_b_m", o.phase_sigma_b_m, nonneg(1.0), "m",
           "likewise (a and b not both 0; RTKLIB's 0.003)");
  v.number("code_phase_ratio", o.code_phase_ratio, between(1.0, 1e4), "",
           "code sigma = this × phase sigma (RTKLIB's eratio 100)");
  v.choice("code_noise", o.code_noise,
           {{"model", CodeNoise::kModel}, {"measured", CodeNoise::kMeasured}},
           "`model`: the code variance is code_phase_ratio² × the phase model (white, as "
           "RTKLIB); `measured`: that times max(1, s²(1 + ρ)/(1 − ρ)/σ²), s² and ρ the variance "
           "and lag-1 correlation of the run's code-minus-phase arcs (docs/rtk.md \"Code "
           "noise\")");
  v.number("code_noise_prior_factor", o.code_noise_prior_factor, between(1.0, 1e4), "",
           "code_noise measured: the code variance factor of a band (or the PLs) until its "
           "code minus phase has been measured");
  v.boolean("code_noise_elevation", o.code_noise_elevation,
            "code_noise measured: fit the measured code-minus-phase variance as a + b/sin²(el) "
            "(a, b >= 0) and give each signal its own factor max(1, g·(a + b/sin²el)/σ²_model) "
            "instead of its class's one factor");
  v.boolean("phase_noise_measured", o.phase_noise_measured,
            "the phase variance times max(1, k²), k² the reported fixes' DD phase residuals' "
            "r'R⁻¹r per degree of freedom (per class; from 20 degrees of freedom on)");
  v.boolean("phase_correlation", o.phase_correlation,
            "code_noise measured: the phase variance of the filter update times (1 + ρ)/(1 − ρ), "
            "ρ the class's measured code-minus-phase lag-1 correlation (carrier multipath shares "
            "the code's reflections); the residual tests keep the white variance");
  v.number("pl_phase_sigma_m", o.pl_phase_sigma_m, between(1e-5, 1.0), "m",
           "pseudolite undifferenced phase sigma, no elevation model");
  v.number("ambiguity_rw_cyc_sqrt_s", o.ambiguity_rw_cyc_sqrt_s, nonneg(1e3), "cycles/sqrt(s)",
           "random walk of the float ambiguities");
  v.number("initial_ambiguity_sigma_m", o.initial_ambiguity_sigma_m, between(1e-3, 1e3), "m",
           "sigma of λN when an arc starts");
  v.number("position_rw_m_sqrt_s", o.position_rw_m_sqrt_s, nonneg(1e6), "m/sqrt(s)",
           "kinematic: position process noise (large = no motion model)");
  v.number("max_innovation_m", o.max_innovation_m, between(1e-3, 1e6), "m",
           "a double-differenced phase residual beyond this rejects the signal at that epoch");
  v.number("postfit_sigma_factor", o.postfit_sigma_factor, nonneg(1e3), "",
           "post-fit test: a DD phase residual beyond this many sigmas restarts its arc (0: off, "
           "else >= 2)");
}

// SlipOptions (ranges: SlipOptions::validate()).
void rtks_slip_keys(schema::Visitor& v, SlipOptions& s) {
  v.number("doppler_threshold_cyc", s.doppler_threshold_cyc, nonneg(1e6), "cycles",
           "|ΔΦ − Doppler-predicted ΔΦ|, the receiver's common mode removed, above this declares "
           "a slip (at 1 s spacing; scaled with the spacing)");
  v.number("doppler_noise_factor", s.doppler_noise_factor, nonneg(100.0), "",
           "the Doppler threshold is at least this × the receiver's Doppler noise measured "
           "from the epoch (1.4826 × MAD of its residuals, >= 5 signals); 0 = fixed threshold "
           "only");
  v.number("geometry_free_threshold_m", s.geometry_free_threshold_m, nonneg(1e3), "m",
           "jump of the geometry-free phase λ1Φ1 − λ2Φ2 between epochs (two or more bands)");
  v.number("geometry_free_rate_m_s", s.geometry_free_rate_m_s, nonneg(1.0), "m/s",
           "allowed drift of the geometry-free combination per second of spacing (the "
           "ionosphere's own change; 0.002 m/s = 1.2 TECU/min)");
  v.number("code_phase_threshold_m", s.code_phase_threshold_m, nonneg(1e6), "m",
           "jump of code minus phase range between epochs");
  v.number("max_gap_s", s.max_gap_s, between(0.0, 86400.0), "s",
           "a phase gap longer than this (beyond the data's epoch spacing) starts a new arc");
}

}  // namespace

void rtk_schema(schema::Visitor& v, RtkConfig& c) {
  rtks_run_keys(v, c);
  ls_schema(v, c.ls);
  rtks_ar_keys(v, c.rtk);
  rtks_filter_keys(v, c.rtk);
  v.section("slips", [&] { rtks_slip_keys(v, c.rtk.slips); });
}

std::string rtk_cli_name(std::string_view key) {
  static const std::vector<std::string> ls_keys = [] {
    schema::Catalogue cat;
    LsKeys k;
    ls_schema(cat, k);
    std::vector<std::string> names;
    for (const auto& row : cat.rows())
      names.push_back(row.path);
    return names;
  }();
  for (const std::string& k : ls_keys)
    if (k == key) return ls_cli_name(key);
  std::string s = "--" + std::string(key);
  for (char& ch : s)
    if (ch == '_' || ch == '.') ch = '-';
  return s;
}

void validate_rtk_config(const RtkConfig& c, const std::string& what) {
  try {
    c.rtk.validate();
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: {}", what, e.what()));
  }
  if (!(c.ls.sat_sigma_a_m + c.ls.sat_sigma_b_m > 0.0))
    throw InputError(what + ": sat_sigma_a_m and sat_sigma_b_m must not both be 0");
}

RtkConfig read_rtk_config(const std::string& file, const RtkConfig& defaults) {
  RtkConfig c = defaults;
  const YAML::Node root = yaml::load_file(file);
  if (root.IsNull()) return c;  // an empty file: every default
  if (!root.IsMap()) throw InputError(file, yaml::line_of(root), "expected a map of rtk keys");
  schema::YamlRead read(root, file);
  read.run([&c](schema::Visitor& v) { rtk_schema(v, c); });
  try {
    validate_rtk_config(c, "rtk options");
  } catch (const InputError& e) {
    throw InputError(file, 0, e.what());
  }
  return c;
}

void check_rtk_pls(const RtkConfig& c, bool have_pl_config, const std::string& what) {
  SelectionOptions sel;
  parse_pl_selection(c.pls, sel);
  if (!have_pl_config && !sel.all_pls && !sel.pls.empty())
    throw InputError(what + ": pls: '" + c.pls +
                     "' names pseudolites but no pseudolite configuration (--pl) was given");
}

std::string describe_rtk_config(const RtkConfig& c) {
  RtkConfig copy = c;  // the visitor takes fields by reference; the writer only reads them
  schema::YamlWrite out;
  rtk_schema(out, copy);
  return out.str();
}

LsRunOptions rtk_ls_run_options(const RtkConfig& c) {
  LsRunOptions o;
  apply_ls_keys(c.ls, o, "code");
  parse_pl_selection(c.pls, o.selection);
  o.keep_rows = true;
  return o;
}

std::string rtk_keys_markdown() {
  schema::Catalogue cat;
  RtkConfig c;
  rtk_schema(cat, c);
  return cat.markdown([](const std::string&) { return true; });
}

}  // namespace plnav::rtk
