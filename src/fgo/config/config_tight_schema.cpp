// The run-file keys of tight coupling (coupling, gnss, tight): part of fuse_schema.
#include <cmath>

#include <fmt/format.h>

#include "config_keys.hpp"
#include "plnav/core/error.hpp"
#include "plnav/core/geodesy.hpp"
#include "plnav/core/limits.hpp"
#include "plnav/gnss/ls_epoch.hpp"
#include "plnav/gnss/receiver_class.hpp"

namespace plnav::fgo::fuse_keys {

namespace {

using schema::Custom;
using yaml::between;
using yaml::Range;
using yaml::zero_or;

/// gnss.receiver_class / gnss.base_receiver_class (the base defaults to the rover's class):
/// their defaults go into c before any other key is read, so explicit keys override them.
void apply_classes(const yaml::Reader& r, const YAML::Node& n, FuseConfig& c) {
  const std::string rover = receiver_class_key(r, n, "receiver_class", c.gnss.receiver_class);
  const std::string base = receiver_class_key(
      r, n, "base_receiver_class", n["receiver_class"] ? rover : c.gnss.base_receiver_class);
  apply_receiver_classes(receiver_pair_defaults(receiver_class(rover), receiver_class(base)), c);
}

YAML::Node flow_list() {
  YAML::Node n(YAML::NodeType::Sequence);
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

void gnss_section(schema::Visitor& v, FuseConfig& c) {
  GnssInputs& g = c.gnss;
  v.custom("receiver_class",
           {"",
            "`ublox`, `sdr`, `geodetic`",
            "the rover's estimator receiver class (docs/ls.md \"Receiver classes\"): the "
            "defaults of the keys that say \"class\"; an unknown name is an error at its line "
            "listing the valid ones. Explicit keys override the class values, wherever they "
            "stand in the file",
            [&c](const yaml::Reader& r, const YAML::Node& map, const YAML::Node&) {
              apply_classes(r, map, c);
            },
            [&g] { return std::optional<YAML::Node>(YAML::Node(g.receiver_class)); },
            {},
            true});
  v.custom("base_receiver_class",
           {"", "`ublox`, `sdr`, `geodetic`", "the base's class (default: the rover's)",
            [&c](const yaml::Reader& r, const YAML::Node& map, const YAML::Node&) {
              if (!map["receiver_class"]) apply_classes(r, map, c);  // else read with it
            },
            [&g] { return std::optional<YAML::Node>(YAML::Node(g.base_receiver_class)); },
            "the rover's", true});
  v.path("rover", g.rover_file, "RINEX observation file of the rover");
  v.path("base", g.base_file,
         "RINEX observation file of the base; absent: undifferenced, the rover alone "
         "(\"Undifferenced\": class defaults of the rover alone)");
  v.custom(
      "withhold",
      withhold_key(c.withhold,
                   "`[{start_s, duration_s}, ...]`: no GNSS measurement of the rover epochs in "
                   "[start_s, start_s + duration_s) after the rover file's first epoch is used "
                   "(the IMU bridges them); the LS fixes of those epochs are scored against "
                   "the output, in total and per window (\"Withheld windows\")"));
  v.path("pl_config", g.pl_config_file, "pseudolite configuration (docs/models.md); empty: none");
  v.custom("nav", {"path", "a path or a list of paths", "broadcast navigation file(s)",
                   [&g](const yaml::Reader& r, const YAML::Node&, const YAML::Node& nav) {
                     g.nav_files.clear();
                     if (!nav.IsSequence()) {
                       g.nav_files.push_back(file_of(r, nav, "nav"));
                       return;
                     }
                     for (const YAML::Node& one : nav)
                       g.nav_files.push_back(file_of(r, one, "nav"));
                   },
                   [&g] {
                     YAML::Node list = flow_list();
                     for (const std::string& f : g.nav_files)
                       list.push_back(f);
                     return std::optional<YAML::Node>(list);
                   },
                   "—"});
  // One base position in either form, read by yaml::read_position (two forms refused).
  v.custom("base_llh_deg_m",
           {"deg, deg, m", kLlhRange,
            "base antenna; absent (and no `base_xyz_m`): the base's APPROX POSITION "
            "XYZ; given: refused more than 1 km from it (docs/limits.md); either is refused more "
            "than 100 m from an SPP of the base's own observations (docs/ls.md)",
            [&g](const yaml::Reader& r, const YAML::Node& map, const YAML::Node&) {
              read_base_position(r, map, g);
            },
            [&g]() -> std::optional<YAML::Node> {
              if (!g.has_base_llh) return std::nullopt;
              return vec3_node(g.base_llh_deg_m);
            },
            "header"});
  v.custom("base_xyz_m",
           {"m", "ECEF, a height in [-1000, 50000] m",
            "base antenna in ECEF, instead of `base_llh_deg_m` (give one of them or neither); "
            "checked against the header as `base_llh_deg_m` is",
            [&g](const yaml::Reader& r, const YAML::Node& map, const YAML::Node&) {
              read_base_position(r, map, g);
            },
            [&g]() -> std::optional<YAML::Node> {
              if (!g.has_base_xyz) return std::nullopt;
              return vec3_node(g.base_xyz_m);
            }});
  ls_selection_keys(v, g.ls);  // code, max_gps, elevation_mask_deg (docs/ls.md "LS options")
  v.custom(
      "pls",
      {"", "`all`, `none` or a list of ids", "PL ids to use (`[PL01]`), `none` (= `[]`) or `all`",
       [&g](const yaml::Reader& r, const YAML::Node&, const YAML::Node& p) {
         if (p.IsScalar() && (p.Scalar() == "all" || p.Scalar() == "none")) {
           g.all_pls = p.Scalar() == "all";
           g.pls.clear();
         } else if (p.IsSequence()) {
           g.all_pls = false;
           g.pls.clear();
           for (const auto& id : p)
             g.pls.push_back(r.text(id, "pls"));
         } else {
           r.fail_key(p, "pls", "expected a list of PL ids, e.g. [PL01, PL02], all or none");
         }
       },
       [&g] {
         if (g.all_pls || g.pls.empty())
           return std::optional<YAML::Node>(YAML::Node(g.all_pls ? "all" : "none"));
         YAML::Node list = flow_list();
         for (const std::string& id : g.pls)
           list.push_back(id);
         return std::optional<YAML::Node>(list);
       }});
  ls_weighting_keys(v, g.ls);  // sat_sigma_a_m, sat_sigma_b_m, pl_sigma_m
}

void tight_section(schema::Visitor& v, TightOptions& t) {
  const Range density = between(limits::kMinNoiseDensity, limits::kMaxNoiseDensity);
  const Range range_sigma = between(limits::kMinRangeSigma_m, limits::kMaxClockBias_m);
  v.number("clock_white_frequency_m_sqrt_s", t.clock_white_frequency_m_sqrt_s, density, "m/sqrt(s)",
           "`sqrt(q_wf)` of the relative clock: rover and base densities added in variance; "
           "default the class pair's (undifferenced: the rover's own clock and class)");
  v.number("clock_random_walk_frequency_m_s_sqrt_s", t.clock_random_walk_frequency_m_s_sqrt_s,
           density, "m/s/sqrt(s)", "`sqrt(q_rw)`, likewise; default the class pair's");
  v.number("prior_clock_m", t.prior_clock_m, range_sigma, "m", "first-node clock prior sigma");
  v.number("prior_clock_drift_m_s", t.prior_clock_drift_m_s,
           between(limits::kMinVelocitySigma_m_s, limits::kMaxClockDrift_m_s), "m/s",
           "first-node clock drift prior sigma");
  v.boolean("estimate_pl_bias", t.estimate_pl_bias,
            "GPS–PL bias state (also on when the LS estimates one)");
  v.number("pl_bias_rw_m_sqrt_s", t.pl_bias_rw_m_sqrt_s, density, "m/sqrt(s)", "its random walk");
  v.number("prior_pl_bias_m", t.prior_pl_bias_m, range_sigma, "m", "its prior sigma about 0");
  v.number("system_bias_rw_m_sqrt_s", t.system_bias_rw_m_sqrt_s, density, "m/sqrt(s)",
           "undifferenced: random walk of each inter-system bias (Galileo − GPS), nearly "
           "constant over hours (\"Undifferenced\")");
  v.number("prior_system_bias_m", t.prior_system_bias_m, range_sigma, "m",
           "its prior sigma about 0");
  v.boolean("estimate_pl_clock", t.estimate_pl_clock,
            "undifferenced: a clock state per pseudolite; off: the PL clocks are known");
  v.number("pl_clock_rw_m_sqrt_s", t.pl_clock_rw_m_sqrt_s, density, "m/sqrt(s)",
           "random walk of each PL clock (m): a free-running OCXO/TCXO-class oscillator "
           "(\"Undifferenced\")");
  v.number("prior_pl_clock_m", t.prior_pl_clock_m, range_sigma, "m",
           "its prior sigma about the signals' value at the PL's first epoch");
  loss_key(v, t.loss, "robust loss on pseudorange and range-rate factors");
  v.number("loss_scale", t.loss_scale, between(kMinSigmaScale, kMaxSigmaScale), "sigma",
           "robust-loss threshold (whitened)");
  v.boolean("doppler", t.use_doppler,
            "range-rate factors from the Doppler of each code's own band (D1C for C1C), at the "
            "rover and the base (undifferenced: the rover)");
  v.number("doppler_sigma_m_s", t.doppler_sigma_m_s,
           between(limits::kMinVelocitySigma_m_s, limits::kMaxSpeed_m_s), "m/s",
           "sigma of a single-differenced range rate: `sqrt(rover moving² + base static²)` of "
           "the classes (undifferenced: the rover class's moving figure)");
  v.number("pseudorange_sigma_scale", t.pseudorange_sigma_scale,
           between(kMinSigmaScale, kMaxSigmaScale), "",
           "multiplies every pseudorange sigma: `sqrt(coth(1 s/(2τ)))` of the rover class's "
           "multipath τ (\"Tight coupling\"); default the class's");
  v.choice("clock_jumps", t.clock_jumps,
           {{"repair", ClockJumps::kRepair}, {"off", ClockJumps::kOff}},
           "1 ms receiver clock jumps (\"Clock jumps\"): `repair` removes them from the "
           "pseudoranges (and resets the clock state where a step cannot be decided); `off` "
           "leaves the data as it is: each detected jump is a trust warning");
  v.boolean("carrier_phase", t.carrier_phase,
            "single-differenced carrier-phase factors with a float ambiguity per arc, fixed "
            "in double differences by LAMBDA after the float solve (\"Carrier phase\"; batch "
            "and fixed lag, with a base only)");
  v.number("phase_sigma_m", t.phase_sigma_m, between(1e-4, 1.0), "m",
           "per-receiver zenith phase sigma: a satellite's single difference gets "
           "`sqrt(2)·σ·sqrt(1 + 1/sin²el)` (RTKLIB's default a = b = 0.003 m), a PL the "
           "zenith value `2σ`");
  v.number("phase_sigma_scale", t.phase_sigma_scale, between(kMinSigmaScale, kMaxSigmaScale), "",
           "multiplies every phase sigma; the class's `pseudorange_sigma_scale` (ublox 5.48: "
           "carrier multipath correlated over the code's τ) gives a consistent covariance and, "
           "with `fixed_max_sigma_m`, no wrong fix, at a lower fixed share (\"Carrier "
           "phase\")");
  v.number("ar_ratio_threshold", t.ar_ratio_threshold, between(1.0, 1000.0), "",
           "ratio test of the integer fix: second-best / best squared norm");
  v.boolean("ar_partial", t.ar_partial,
            "partial fixing: drop the largest-variance double differences until the ratio "
            "test passes");
  v.integer("ar_min_ambiguities", t.ar_min_ambiguities, 1, 1000, "",
            "fewest double differences a (partial) fix may have");
  v.number(
      "ar_min_success_rate", t.ar_min_success_rate, between(0.0, 1.0), "",
      "batch and fixed lag: an integer set (the batch's per stretch, the fixed lag's per "
      "update) is accepted only when the bootstrapped success rate (ADOP) of its "
      "conditional float covariance (given the DDs fixed before; fixed lag: the held ones with "
      "ar_condition_on_held) is at least this "
      "too (\"Carrier phase\"); 0 = ratio test only");
  v.boolean("phase_bridge", t.phase_bridge,
            "fixed lag: a phase returning under a new arc after a short gap continues the old "
            "arc (ambiguity and fix kept) when it matches the window's IMU prediction within "
            "4 sigma (\"Carrier phase in the fixed lag\")");
  v.number("phase_bridge_gap_s", t.phase_bridge_gap_s, between(0.0, 60.0), "s",
           "fixed lag: longest gap a phase_bridge may span");
  v.boolean("ar_condition_on_held", t.ar_condition_on_held,
            "fixed lag: the integer search runs on the DDs not yet held, conditioned on the "
            "held ones (partial down to 1 DD when `fixed_min_dd` are held); `false`: one "
            "search on every DD at the node (\"Carrier phase in the fixed lag\")");
  v.integer("ar_prior_hold_updates", t.ar_prior_hold_updates, 0, 1000, "",
            "fixed lag: a held relation enters the marginal prior once both arcs were held "
            "through this many validated updates; 0 = never");
  v.boolean("phase_multipath", t.phase_multipath,
            "fixed lag (experiment): an arc's slot is tied node to node by the increment of a "
            "Gauss-Markov phase multipath (sigma: the row's, tau below) instead of the "
            "near-constant walk (\"Carrier phase in the fixed lag\")");
  v.number("phase_multipath_tau_s", t.phase_multipath_tau_s, between(0.1, 3600.0), "s",
           "fixed lag: correlation time of the satellites' phase multipath (default: the rover "
           "receiver class's multipath tau)");
  v.number("pl_phase_multipath_tau_s", t.pl_phase_multipath_tau_s, between(0.0, 3600.0), "s",
           "fixed lag: correlation time of the pseudolites' phase multipath; 0 = "
           "phase_multipath_tau_s");
  v.number("phase_multipath_sigma_scale", t.phase_multipath_sigma_scale, between(0.01, 100.0), "",
           "fixed lag: phase multipath sigma over the row's phase sigma");
  v.boolean("ar_per_stretch", t.ar_per_stretch,
            "integer resolution per stretch between the epochs with fewer than 4 phase rows, "
            "in time order, each conditioned on the DDs already fixed (\"Carrier phase\"); "
            "`false`: one LAMBDA on every DD of the run");
  v.integer("fixed_min_dd", t.fixed_min_dd, 1, 1000, "",
            "fewest fixed double differences among an epoch's arcs for its label `fixed` (3: the "
            "position's unknowns)");
  v.number(
      "fixed_max_sigma_m", t.fixed_max_sigma_m, between(0.0, 100.0), "m",
      "batch: an epoch is labelled fixed only when the 3D formal sigma of its fixed position "
      "(with the phase variance factor) is at most this; 0 = no bound; the fixed lag has none yet");
  v.boolean("phase_variance_factor", t.phase_variance_factor,
            "batch: scale the fixed positions' formal covariance by the float solve's phase "
            "χ²/dof (at least 1)");
  // Time-correlated carrier multipath (helper gm): one block.
  v.number("phase_mp_tau_s", t.phase_mp_tau_s, between(0.0, 3600.0), "s",
           "batch, experiment: correlation time of a first-order Gauss-Markov multipath state "
           "per arc added to its phase factors (\"Time-correlated carrier multipath\"); 0 = "
           "off");
  v.number("phase_mp_sigma_m", t.phase_mp_sigma_m, between(1e-4, 1.0), "m",
           "batch: zenith sigma of that single-differenced multipath state (a satellite's "
           "grows as `sqrt((1 + 1/sin²el)/2)`)");
}

}  // namespace

void tight_sections(schema::Visitor& v, FuseConfig& c) {
  v.choice("coupling", c.coupling, {{"loose", Coupling::kLoose}, {"tight", Coupling::kTight}},
           "`loose` (positions file) or `tight` (the `gnss` section)");
  v.when(c.coupling == Coupling::kTight, [&] {
    v.section("gnss", [&] { gnss_section(v, c); });
    v.section("tight", [&] { tight_section(v, c.tight); });
  });
}

}  // namespace plnav::fgo::fuse_keys
