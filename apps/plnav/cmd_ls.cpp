// `plnav ls`: GNSS/PL least squares from RINEX (SPP, or single differences against a base).
// Options, output columns and status words: docs/ls.md.
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>

#include <fmt/format.h>

#include "command.hpp"
#include "plnav/core/error.hpp"
#include "plnav/core/geodesy.hpp"
#include "plnav/core/limits.hpp"
#include "plnav/core/text.hpp"
#include "plnav/gnss/atmosphere.hpp"
#include "plnav/gnss/base_position.hpp"
#include "plnav/gnss/ls_epoch.hpp"
#include "plnav/gnss/ls_output.hpp"
#include "plnav/gnss/ls_schema.hpp"
#include "plnav/gnss/receiver_class.hpp"
#include "plnav/rinex/rinex_nav.hpp"
#include "plnav/rinex/rinex_obs.hpp"
#include "schema_cli.hpp"

namespace plnav::cli {
namespace {

struct LsArgs {
  std::string rover, base, base_llh, base_xyz, pl_config, out;
  double max_pdop = 0.0;  ///< > 0: epochs with a larger PDOP keep no position.
  std::vector<std::string> nav;
  std::string pls = "all", format = "csv";
  /// The LS options (plnav/gnss/ls_schema.hpp): --code, --max-gps, --elev-mask, --sigma-a,
  /// --sigma-b, --pl-sigma, --iono-coeffs, --systems, --chi2, --chi2-pfa, --pl-bias, --smooth.
  SchemaCli ls_options{&ls_cli_name};
  /// Estimator receiver classes (docs/ls.md "Receiver classes"); base: empty = the rover's.
  std::string receiver_class = std::string(kDefaultReceiverClass), base_receiver_class;
  double match_tol_s = 0.1;
  bool no_iono = false, no_tropo = false, sd_atmosphere = false;
  bool scale_cov = false;
};

Llh parse_llh(const std::string& text) {
  const auto f = split(trim(text), ",", false);
  double v[3];
  if (f.size() != 3) throw InputError("--base-llh: expected LAT,LON,H, got '" + text + "'");
  for (int i = 0; i < 3; ++i) {
    if (parse_double(trim(f[size_t(i)]), v[i]) != FieldStatus::kOk) {
      throw InputError("--base-llh: '" + std::string(f[size_t(i)]) + "' is not a number");
    }
  }
  if (std::abs(v[0]) > 90.0 || std::abs(v[1]) > 360.0 || std::abs(v[2]) > 1.0e5) {
    throw InputError("--base-llh: '" + text + "' is out of range");
  }
  return {v[0], v[1], v[2]};
}

/// --base-xyz X,Y,Z (ECEF m), within the height limits of the ellipsoid.
Eigen::Vector3d parse_xyz(const std::string& text) {
  const auto f = split(trim(text), ",", false);
  double v[3];
  if (f.size() != 3) throw InputError("--base-xyz: expected X,Y,Z (ECEF m), got '" + text + "'");
  for (int i = 0; i < 3; ++i)
    if (parse_double(trim(f[size_t(i)]), v[i]) != FieldStatus::kOk)
      throw InputError("--base-xyz: '" + std::string(f[size_t(i)]) + "' is not a number");
  const Eigen::Vector3d p(v[0], v[1], v[2]);
  const double r = p.norm();
  const double h = r > 6.0e6 && r < 7.0e6 ? llh_from_ecef(p).h_m : -1e30;
  if (!(h >= limits::kMinHeight_m && h <= limits::kMaxHeight_m))
    throw InputError(fmt::format("--base-xyz: '{}' is not within {}..{} m of the ellipsoid", text,
                                 limits::kMinHeight_m, limits::kMaxHeight_m));
  return p;
}

/// --receiver-class / --base-receiver-class: the weighting defaults of the pair (SPP: the
/// rover's class alone, i.e. the pair of two of them).
ReceiverPairDefaults class_defaults(const LsArgs& a) {
  const auto named = [](const std::string& option, const std::string& name) {
    try {
      return receiver_class(name);
    } catch (const InputError& e) {
      throw InputError(option + ": " + e.what());
    }
  };
  const ReceiverClass rover = named("--receiver-class", a.receiver_class);
  if (!a.base_receiver_class.empty() && a.base.empty())
    throw InputError("--base-receiver-class needs --base");
  const ReceiverClass base =
      a.base_receiver_class.empty() ? rover : named("--base-receiver-class", a.base_receiver_class);
  return receiver_pair_defaults(rover, base);
}

LsRunOptions run_options(const LsArgs& a) {
  LsRunOptions o;
  // The options not given keep the estimator's defaults (the sigmas: the class pair's).
  LsKeys k;
  set_class_defaults(k, class_defaults(a));
  a.ls_options.apply([&k](schema::Visitor& v) { ls_schema(v, k); });
  if (!(k.sat_sigma_a_m + k.sat_sigma_b_m > 0.0))
    throw InputError("--sigma-a, --sigma-b: must not both be 0");
  apply_ls_keys(k, o, "--code");
  parse_pl_selection(a.pls, o.selection);
  o.ls.scale_by_variance_factor = a.scale_cov;
  if (!(a.match_tol_s >= 0.0)) throw InputError("--match-tol: must be >= 0");
  o.match_tolerance_s = a.match_tol_s;
  o.models.ionosphere = !a.no_iono;
  if (o.klobuchar_override.valid && a.no_iono)
    throw InputError("--iono-coeffs and --no-iono: give one of them");
  o.models.troposphere = !a.no_tropo;
  o.sd_model_atmosphere = a.sd_atmosphere;
  return o;
}

void add_skips(std::map<std::string, long>& to, const std::string& who,
               const std::map<std::string, long>& from) {
  for (const auto& [k, v] : from)
    to[who + "." + k] += v;
}

void run_ls(const LsArgs& a) {
  const LsRunOptions opt = run_options(a);
  if (a.format != "csv" && a.format != "pos") throw InputError("--format: expected csv or pos");
  const RinexObs rover = read_rinex_obs(a.rover);
  std::unique_ptr<RinexObs> base;
  if (!a.base.empty()) base = std::make_unique<RinexObs>(read_rinex_obs(a.base));
  const NavData nav = read_rinex_nav(a.nav);
  const EphemerisStore store(nav);
  PlConfig pls;
  if (!a.pl_config.empty()) pls = load_pl_config(a.pl_config);

  LsInputs in;
  in.rover = &rover;
  in.base = base.get();
  in.ephemeris = &store;
  in.klobuchar = nav.klobuchar;
  in.pl_config = a.pl_config.empty() ? nullptr : &pls;
  if (!a.base_llh.empty() && !a.base_xyz.empty())
    throw InputError("--base-llh and --base-xyz: give one of them");
  if (!base && (!a.base_llh.empty() || !a.base_xyz.empty()))
    throw InputError("--base-llh / --base-xyz need --base");
  if (a.max_pdop < 0.0) throw InputError("--max-pdop must be >= 0 (0: no limit)");
  if (base) {
    if (!a.base_llh.empty()) {
      in.base_ecef_m = ecef_from_llh(parse_llh(a.base_llh));
      check_base_position(in.base_ecef_m, base->header, a.base, {"--base-llh", "", 0});
    } else if (!a.base_xyz.empty()) {
      in.base_ecef_m = parse_xyz(a.base_xyz);
      check_base_position(in.base_ecef_m, base->header, a.base, {"--base-xyz", "", 0});
    } else if (base->header.has_approx_position) {
      in.base_ecef_m = base->header.approx_position_ecef_m;
      const Llh l = llh_from_ecef(in.base_ecef_m);
      std::cerr << fmt::format(
          "plnav ls: warning: no --base-llh/--base-xyz; using the base header APPROX POSITION XYZ "
          "({:.9f}, {:.9f}, {:.4f}); an error in it shifts every position by the same amount\n",
          l.lat_deg, l.lon_deg, l.h_m);
    } else {
      throw InputError(a.base, 0,
                       "no APPROX POSITION XYZ in the header: give --base-llh or --base-xyz");
    }
    // The position used (given or the header's) against an SPP of the base's own observations
    // (issue 20 item 4): a wrong header or a wrong given point is refused, naming both.
    const BasePositionSource src =
        !a.base_llh.empty() ? BasePositionSource{"--base-llh", "", 0}
        : !a.base_xyz.empty()
            ? BasePositionSource{"--base-xyz", "", 0}
            : BasePositionSource{"APPROX POSITION XYZ", a.base,
                                 rinex_header_line(a.base, "APPROX POSITION XYZ")};
    const BaseSpp spp = check_base_against_spp(in.base_ecef_m, *base, in, opt, src);
    std::cerr << base_spp_note("plnav ls", in.base_ecef_m, spp);
  }
  const LsRun run = run_least_squares(in, opt);
  if (run.epochs_without_iono > 0)  // also in the summary below, with the count
    std::cerr << "plnav ls: warning: no Klobuchar coefficients in the nav file(s) and no "
                 "--iono-coeffs: "
              << run.epochs_without_iono << " epochs without ionosphere correction\n";

  std::ofstream file;
  if (!a.out.empty()) {
    file.open(a.out);
    if (!file) throw InputError(a.out, 0, "cannot open for writing");
  }
  std::ostream& os = a.out.empty() ? std::cout : file;
  LsOutputOptions oo;
  oo.max_pdop = a.max_pdop;
  if (a.format == "csv") {
    write_ls_csv(os, run, oo);
  } else {
    PosHeaderInfo info;
    info.input_files = {a.rover};
    if (base) info.input_files.push_back(a.base);
    info.input_files.insert(info.input_files.end(), a.nav.begin(), a.nav.end());
    info.mode = base ? "dgps" : "single";
    info.elev_mask_deg = opt.selection.elev_mask_rad * kRadToDeg;
    write_ls_pos(os, run, info, oo);
  }
  os.flush();
  if (!os) throw InputError(a.out.empty() ? "stdout" : a.out, 0, "write failed");
  std::map<std::string, long> skips;
  add_skips(skips, "rover", rover.skipped);
  if (base) add_skips(skips, "base", base->skipped);
  add_skips(skips, "nav", nav.skipped);
  write_ls_summary(std::cerr, run, skips);
  std::cerr << fmt::format(
      "weighting: receiver_class {}{}: sat_sigma_a_m {:g}, sat_sigma_b_m {:g}, pl_sigma_m {:g} "
      "(undifferenced; PL config sigma_m overrides per PL)\n",
      a.receiver_class, base ? " (base " + class_defaults(a).base_class + ")" : "",
      opt.ls.sat_sigma_a_m, opt.ls.sat_sigma_b_m, opt.ls.pl_sigma_m);
  if (a.max_pdop > 0.0) {
    long above = 0;
    for (const LsEpochResult& e : run.epochs)
      above += has_position(e.status) && !ls_epoch_written(e, oo);
    std::cerr << fmt::format("  epochs with PDOP above {:g} (written as {}) {}\n", a.max_pdop,
                             kPdopAboveMaxStatus, above);
  }
}

void setup_ls(CLI::App& app) {
  auto a = std::make_shared<LsArgs>();
  app.add_option("--rover", a->rover, "Rover RINEX observation file")->required();
  app.add_option("--base", a->base, "Base RINEX observation file (omit for SPP)");
  app.add_option("--nav", a->nav, "RINEX navigation file (repeatable)")->required();
  app.add_option("--base-llh", a->base_llh,
                 "Base antenna LAT,LON,H (deg, deg, m ellipsoidal); default: base header position");
  app.add_option("--base-xyz", a->base_xyz,
                 "Base antenna X,Y,Z (ECEF m); alternative to --base-llh");
  app.add_option("--max-pdop", a->max_pdop,
                 "Epochs with a larger PDOP keep no position (status pdop_above_max; 0: no limit)")
      ->capture_default_str();
  app.add_option("--pl-config", a->pl_config, "Pseudolite YAML configuration");
  // The LS options, from their one declaration (docs/ls.md "LS options"); the sigmas'
  // defaults shown are the default class's.
  {
    LsKeys shown;
    a->ls_options.add(app, [&shown](schema::Visitor& v) { ls_schema(v, shown); });
  }
  app.add_option("--pls", a->pls, "Pseudolites: PL01,PL02 | all | none")->capture_default_str();
  app.add_option("--format", a->format, "Output: csv | pos")->capture_default_str();
  app.add_option("--out", a->out, "Output file (default stdout)");
  app.add_option("--receiver-class", a->receiver_class,
                 "Estimator receiver class of the rover: " + receiver_class_list() +
                     " (default weighting, docs/ls.md)")
      ->capture_default_str();
  app.add_option("--base-receiver-class", a->base_receiver_class,
                 "Receiver class of the base (default: the rover's)");
  app.add_option("--match-tol", a->match_tol_s, "Rover/base epoch match tolerance (s)")
      ->capture_default_str();
  app.add_flag("--no-iono", a->no_iono, "SPP: no Klobuchar ionosphere");
  app.add_flag("--no-tropo", a->no_tropo, "SPP: no Saastamoinen troposphere");
  app.add_flag("--sd-atmosphere", a->sd_atmosphere,
               "Single differences: apply the modelled rover-base atmosphere difference");
  app.add_flag("--scale-cov", a->scale_cov,
               "Scale the covariance by the a-posteriori variance factor");
  app.callback([a] { run_ls(*a); });
}

const bool registered_ls =
    register_command({"ls", "GNSS/PL least squares (SPP or single differences)", &setup_ls});

}  // namespace
}  // namespace plnav::cli
