// `plnav evaluate --truth FILE --est FILE [--est FILE ...]`: errors and metrics of users' own
// trajectories against a reference, the paper's table, JSON/Markdown/CSV, SVG plots and KML.
// docs/evaluate.md.
#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "command.hpp"
#include "plnav/core/error.hpp"
#include "plnav/core/limits.hpp"
#include "plnav/core/table.hpp"
#include "plnav/core/text.hpp"
#include "plnav/eval/metrics.hpp"
#include "plnav/eval/plots.hpp"
#include "plnav/eval/results.hpp"
#include "plnav/io/position_layout.hpp"
#include "plnav/io/trajectory.hpp"
#include "plnav/io/truth.hpp"

namespace plnav::cli {
namespace {

/// Largest GPS week --from/--to accept: the file readers' limit (week_tow_time, ~year 3900).
constexpr double kMaxWeekArg = 100000.0;

struct EvaluateArgs {
  std::string truth;
  std::vector<std::string> est, names;
  std::string json, md, csv, svg_dir, kml, interp = "auto", truth_point = "antenna";
  std::string experiment = "evaluate";
  std::string from, to;  ///< "WEEK:TOW" (GPS) or seconds from the reference's first epoch.
  std::string origin;    ///< "LAT,LON,H" of local ENU/NED plain CSV files.
  /// The layouts of the reference and of the estimates (--truth-* / --est-*; docs/io.md).
  struct Layout {
    std::string columns, time = "auto", format = "auto";
    double time_offset_s = 0.0;
  } truth_layout, est_layout;
  double window_s = 0.0, max_gap_s = 0.0;
  bool common_epochs = false;
  std::string chi2_flagged = to_string(kDefaultFlaggedEpochs);
};

struct Estimate {
  std::string file, name, alg;
  TrajectoryReadReport report;
  std::vector<TrajectoryPoint> points;
};

std::string alg_of(TrajectoryFormat f) {
  switch (f) {
    case TrajectoryFormat::kPlnavLs:
      return "ls";
    case TrajectoryFormat::kPlnavTrajectory:
      return "fgo";
    default:
      return "est";
  }
}

/// The layout options of one side ("truth" or "est"), checked, with the options named.
PositionLayout layout_of(const EvaluateArgs::Layout& l, const std::string& side) {
  PositionLayout p;
  p.names = {"--" + side + "-columns",
             "--" + side + "-time",
             "--" + side + "-time-offset-s",
             "--" + side + "-format",
             "--origin",
             "0,1,2,3 (TIME,P1,P2,P3)"};
  p.time = *parse_position_time(l.time);  // CLI11 checked the value
  if (l.format != "auto") p.frame = *parse_position_frame(l.format);
  p.time_offset_s = l.time_offset_s;
  if (!l.columns.empty())
    p.columns = parse_position_columns_list(l.columns, p.time, p.names.columns);
  validate_layout(p);
  return p;
}

TrajectoryReadOptions read_options(const EvaluateArgs& a, bool truth = false) {
  TrajectoryReadOptions o;
  o.layout = truth ? layout_of(a.truth_layout, "truth") : layout_of(a.est_layout, "est");
  o.chi2_flagged = parse_flagged_epochs(a.chi2_flagged, "--chi2-flagged");
  if (!a.origin.empty()) {
    const std::vector<std::string_view> f = split_fields(a.origin, Separator::kComma);
    double v[3];
    if (f.size() != 3 || parse_double(f[0], v[0]) != FieldStatus::kOk ||
        parse_double(f[1], v[1]) != FieldStatus::kOk ||
        parse_double(f[2], v[2]) != FieldStatus::kOk)
      throw InputError("--origin: give LAT_DEG,LON_DEG,H_M (got '" + a.origin + "')");
    o.local_origin = Llh{v[0], v[1], v[2]};
  }
  return o;
}

std::vector<TrajectoryPoint> read_reference(const EvaluateArgs& a) {
  TrajectoryReadOptions o = read_options(a, true);
  o.truth_imu_point = a.truth_point == "imu";
  TrajectoryReadReport rep;
  std::vector<TrajectoryPoint> t = read_trajectory(a.truth, o, &rep);
  if (t.empty()) throw InputError(a.truth, 0, "no reference epochs (every row skipped)");
  if (a.truth_point == "imu" && rep.format != TrajectoryFormat::kPlnavTruth)
    std::cerr << a.truth
              << ": --truth-point imu: this file has one point per epoch; it is taken as given\n";
  return t;
}

/// "WEEK:TOW" (GPS week and seconds of week) or a number of seconds after t0.
GpsTime parse_time_arg(const std::string& opt, const std::string& s, const GpsTime& t0) {
  // Strict, with ranges: the week was cast to int unchecked (2147483648:0 was undefined
  // behaviour and silently kept every epoch).
  const size_t colon = s.find(':');
  double a = 0.0, b = 0.0;
  if (colon == std::string::npos) {
    if (parse_double(s, a) != FieldStatus::kOk)
      throw InputError(opt + ": '" + quote_field(s) +
                       "' is neither WEEK:TOW nor seconds from the first epoch");
    if (!(std::abs(a) <= limits::kMaxDuration_s))
      throw InputError(
          fmt::format("{}: {} s from the first epoch is outside +-{:g} s (7 days, "
                      "the longest recording; docs/limits.md)",
                      opt, format_number(a), limits::kMaxDuration_s));
    return t0 + a;
  }
  if (parse_double(std::string_view(s).substr(0, colon), a) != FieldStatus::kOk ||
      parse_double(std::string_view(s).substr(colon + 1), b) != FieldStatus::kOk)
    throw InputError(opt + ": '" + quote_field(s) +
                     "' is not WEEK:TOW (GPS week, seconds of week)");
  if (!(a >= 0.0 && a <= kMaxWeekArg && a == std::floor(a)))
    throw InputError(fmt::format("{}: GPS week {} is not a whole number in [0, {:g}]", opt,
                                 format_number(a), kMaxWeekArg));
  if (!(b >= 0.0 && b < 604800.0))
    throw InputError(
        fmt::format("{}: time of week {} s is outside [0, 604800) s", opt, format_number(b)));
  return GpsTime::from_week_tow(static_cast<int>(a), b);
}

/// Keeps the estimate points inside [from, to] (either may be absent).
void keep_time_range(const EvaluateArgs& a, const GpsTime& t0, std::vector<Estimate>& est) {
  if (a.from.empty() && a.to.empty()) return;
  // Plain values with flags (not std::optional): GCC 12 warns maybe-uninitialized on the
  // optional's payload here.
  const bool has_from = !a.from.empty(), has_to = !a.to.empty();
  const GpsTime from = has_from ? parse_time_arg("--from", a.from, t0) : t0;
  const GpsTime to = has_to ? parse_time_arg("--to", a.to, t0) : t0;
  if (has_from && has_to && !(from < to))
    throw InputError(fmt::format("--from {} is not before --to {}", a.from, a.to));
  for (Estimate& e : est) {
    std::vector<TrajectoryPoint> kept;
    for (const TrajectoryPoint& p : e.points)
      if ((!has_from || !(p.time < from)) && (!has_to || !(to < p.time))) kept.push_back(p);
    if (kept.empty()) throw InputError(e.file, 0, "no epoch inside --from/--to");
    e.points = std::move(kept);
  }
}

// Keeps the points whose time (within 1 ms) appears in every estimate.
void keep_common_epochs(std::vector<Estimate>& est) {
  auto has = [](const std::vector<TrajectoryPoint>& v, const GpsTime& t) {
    auto it =
        std::lower_bound(v.begin(), v.end(), t - 1e-3,
                         [](const TrajectoryPoint& p, const GpsTime& x) { return p.time < x; });
    return it != v.end() && std::abs(it->time - t) <= 1e-3;
  };
  std::vector<std::vector<TrajectoryPoint>> kept(est.size());
  for (size_t i = 0; i < est.size(); ++i)
    for (const TrajectoryPoint& p : est[i].points) {
      bool all = true;
      for (size_t j = 0; j < est.size() && all; ++j)
        all = j == i || has(est[j].points, p.time);
      if (all) kept[i].push_back(p);
    }
  for (size_t i = 0; i < est.size(); ++i)
    est[i].points = std::move(kept[i]);
}

std::string file_safe(const std::string& s) {
  std::string r;
  for (char c : s)
    r += std::isalnum(static_cast<unsigned char>(c)) || c == '-' ? c : '_';
  return r;
}

void write_plots(const EvaluateArgs& a, const std::vector<TrajectoryPoint>& truth,
                 const std::vector<Estimate>& est, const std::vector<ErrorSeries>& err) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(a.svg_dir, ec);
  if (ec) throw InputError(a.svg_dir, 0, "cannot create folder: " + ec.message());
  PlotOptions po;
  po.window_s = a.window_s;
  std::vector<NamedTrajectory> named;
  for (const Estimate& e : est)
    named.push_back({e.name + " " + e.alg, e.points});
  const fs::path d(a.svg_dir);
  write_text_file((d / "trajectory_enu.svg").string(),
                  render_svg(enu_trajectory_plot(truth, named, truth.front().p_ecef_m, po)));
  const GpsTime t0 = truth.front().time;
  write_text_file((d / "error_2d.svg").string(), render_svg(error_time_plot(err, t0, true, po)));
  write_text_file((d / "error_3d.svg").string(), render_svg(error_time_plot(err, t0, false, po)));
  for (const ErrorSeries& s : err)
    if (std::any_of(s.epochs.begin(), s.epochs.end(), [](const auto& x) { return x.has_dop; }))
      write_text_file((d / ("dop_" + file_safe(s.name) + ".svg")).string(),
                      render_svg(dop_time_plot(s, t0, po)));
  for (const NamedTrajectory& n : named) {  // a tightly coupled run's receiver clock
    const std::vector<SvgPlot> clock = clock_time_plots(n, t0, po);
    if (!clock.empty())
      write_text_file((d / ("clock_" + file_safe(n.name) + ".svg")).string(),
                      render_svg_stack(clock));
  }
}

/// The velocity error line of one estimate (stderr), or why there is none.
std::string velocity_line(const Estimate& e, const Metrics& m, bool truth_has_velocity) {
  if (m.v_epochs > 0)
    return fmt::format(
        "{}: velocity error (ENU) over {} epochs: horizontal RMS {:.3f} m/s, max {:.3f} m/s, 3D "
        "RMS {:.3f} m/s\n",
        e.file, m.v_epochs, m.v_rmse_2d_m_s, m.v_max_2d_m_s, m.v_rmse_3d_m_s);
  if (!truth_has_velocity) return "";
  const bool est_has = std::any_of(e.points.begin(), e.points.end(),
                                   [](const TrajectoryPoint& p) { return p.has_velocity; });
  return fmt::format("{}: no velocity error: {}\n", e.file,
                     est_has ? "no evaluated epoch has a reference velocity"
                             : "the estimate has no velocities (e.g. a plnav ls CSV)");
}

void run_evaluate(const EvaluateArgs& a) {
  if (!a.names.empty() && a.names.size() != a.est.size())
    throw InputError(fmt::format("{} --name for {} --est: give one name per estimate or none",
                                 a.names.size(), a.est.size()));
  if (a.window_s < 0.0) throw InputError("--window-s must be >= 0");
  ErrorOptions eo;
  eo.interp.max_gap_s = a.max_gap_s;
  eo.interp.method = a.interp == "linear"    ? InterpMethod::kLinear
                     : a.interp == "hermite" ? InterpMethod::kHermite
                                             : InterpMethod::kAuto;
  const std::vector<TrajectoryPoint> truth = read_reference(a);
  std::vector<Estimate> est;
  for (size_t i = 0; i < a.est.size(); ++i) {
    Estimate e;
    e.file = a.est[i];
    e.points = read_trajectory(e.file, read_options(a), &e.report);
    e.alg = alg_of(e.report.format);
    e.name = a.names.empty() ? std::filesystem::path(e.file).stem().string() : a.names[i];
    for (const Estimate& o : est)
      if (o.name == e.name && o.alg == e.alg)
        throw InputError(
            fmt::format("two estimates named '{}' of kind {}: give --name", e.name, e.alg));
    est.push_back(std::move(e));
  }
  for (const Estimate& e : est) {  // no epoch in the reference's span: print both spans
    const GpsTime t0 = truth.front().time - 1e-3, t1 = truth.back().time + 1e-3;
    const long inside = std::count_if(e.points.begin(), e.points.end(),
                                      [&](const auto& p) { return p.time >= t0 && p.time <= t1; });
    if (e.points.empty()) continue;
    try {
      require_time_overlap("reference", truth.front().time, truth.back().time, "estimate",
                           e.points.front().time, e.points.back().time, inside, 1,
                           "Set the time scale and offset of the files: --truth-time / --est-time "
                           "gps_s | week_tow | unix_utc_s (with --truth-columns / --est-columns), "
                           "--truth-time-offset-s / --est-time-offset-s (docs/evaluate.md)");
    } catch (const InputError& x) {
      throw InputError(e.file, 0, x.what());
    }
  }
  keep_time_range(a, truth.front().time, est);
  if (a.common_epochs) keep_common_epochs(est);
  const bool truth_has_velocity = std::any_of(
      truth.begin(), truth.end(), [](const TrajectoryPoint& p) { return p.has_velocity; });
  ExperimentResults res;
  res.experiment = a.experiment;
  std::vector<ErrorSeries> err;
  for (const Estimate& e : est) {
    err.push_back(compute_errors(e.points, truth, eo, e.name + " " + e.alg));
    const Metrics m = compute_metrics(err.back());
    res.configuration(e.name, {e.name}).alg(e.alg).per_seed.push_back(m);
    std::cerr << fmt::format(
        "{}: {} epochs evaluated, {} outside the truth, {} without an LS position skipped{}; "
        "3D RMSE {:.3f} m, 3D p95 {:.3f} m\n",
        e.file, m.epochs, m.outside_truth, e.report.skipped_status,
        e.report.format == TrajectoryFormat::kPlnavLs
            ? "; " + e.report.flagged.describe(read_options(a).chi2_flagged)
            : std::string(),
        m.rmse_3d_m, m.p95_3d_m);
    std::cerr << velocity_line(e, m, truth_has_velocity);
  }
  const std::string vel = velocity_text(res);
  std::cout << results_text(res) << (vel.empty() ? "" : "\n" + vel) << std::flush;
  if (!std::cout)
    throw std::runtime_error(std::string("cannot write the table to standard output: ") +
                             std::strerror(errno));
  if (!a.json.empty()) write_text_file(a.json, results_json(res).dump(2) + "\n");
  if (!a.md.empty()) {
    const std::string vmd = velocity_markdown(res);
    write_text_file(a.md, results_markdown(res) + (vmd.empty() ? "" : "\n" + vmd));
  }
  if (!a.csv.empty()) write_text_file(a.csv, results_csv(res));
  if (!a.svg_dir.empty()) write_plots(a, truth, est, err);
  if (!a.kml.empty()) {
    std::vector<NamedTrajectory> named{{"truth", truth}};
    for (const Estimate& e : est)
      named.push_back({e.name + " " + e.alg, e.points});
    write_text_file(a.kml, render_kml(a.experiment, named));
  }
}

void setup_evaluate(CLI::App& app) {
  auto a = std::make_shared<EvaluateArgs>();
  app.add_option("--truth", a->truth,
                 "Reference: plnav truth.csv, trajectory CSV, ls CSV, RTKLIB .pos or plain CSV "
                 "(ECEF, LLH, local ENU/NED with --origin; docs/io.md)")
      ->required();
  app.add_option("--est", a->est,
                 "Estimate: plnav trajectory CSV, ls CSV, RTKLIB .pos or plain CSV (docs/io.md)")
      ->required();
  app.add_option("--name", a->names, "Name of each estimate, in --est order (default: file stem)");
  app.add_option("--json", a->json, "Write results.json");
  app.add_option("--md", a->md, "Write the table as Markdown");
  app.add_option("--csv", a->csv, "Write results.csv");
  app.add_option("--svg-dir", a->svg_dir, "Write SVG plots into this folder");
  app.add_option("--kml", a->kml, "Write a KML file of truth and estimates");
  app.add_option("--window-s", a->window_s, "Plots show only the last S seconds (0: all)");
  app.add_option("--interp", a->interp, "Truth interpolation")
      ->check(CLI::IsMember({"auto", "linear", "hermite"}));
  app.add_option("--max-gap-s", a->max_gap_s,
                 "Reject estimates inside truth gaps longer than this (s; 0: no limit)");
  app.add_option("--truth-point", a->truth_point, "Reference point of a truth.csv")
      ->check(CLI::IsMember({"antenna", "imu"}));
  app.add_flag("--common-epochs", a->common_epochs,
               "Evaluate only epochs present in every estimate (within 1 ms)");
  app.add_option("--chi2-flagged", a->chi2_flagged,
                 "plnav ls CSV epochs flagged by the chi2 test: use | skip | downweight (use and "
                 "downweight evaluate them; as positions.chi2_flagged of fuse; docs/io.md)")
      ->check(CLI::IsMember({"use", "skip", "downweight"}))
      ->capture_default_str();
  app.add_option("--experiment", a->experiment, "Experiment name in results.json");
  app.add_option("--from", a->from,
                 "Evaluate epochs from this time on: WEEK:TOW (GPS) or seconds after the "
                 "reference's first epoch");
  app.add_option("--to", a->to, "Evaluate epochs up to this time (as --from)");
  app.add_option("--origin", a->origin,
                 "LAT_DEG,LON_DEG,H_M: origin of plain CSV files in local ENU/NED metres");
  for (const char* side : {"truth", "est"}) {
    EvaluateArgs::Layout& l = side[0] == 't' ? a->truth_layout : a->est_layout;
    const std::string s = side, what = s == "truth" ? "the reference" : "every estimate";
    app.add_option("--" + s + "-columns", l.columns,
                   "Column map of " + what +
                       " (a file without a recognised header): 0-based TIME,P1,P2,P3 (WEEK,TOW,"
                       "P1,P2,P3 with week_tow), the coordinates in the --" +
                       s + "-format's axis order (docs/io.md)");
    app.add_option("--" + s + "-time", l.time, "Time scale of " + what + "'s time column(s)")
        ->check(CLI::IsMember({"auto", "gps_s", "week_tow", "unix_utc_s"}))
        ->capture_default_str();
    app.add_option("--" + s + "-time-offset-s", l.time_offset_s,
                   "Seconds added to " + what + "'s GPS times (after --" + s + "-time)")
        ->check(CLI::Range(-1e10, 1e10))
        ->capture_default_str();
    app.add_option("--" + s + "-format", l.format,
                   "Frame of " + what +
                       "'s coordinates: enu | ned (with --origin) | ecef | llh "
                       "(auto: from the header)")
        ->check(CLI::IsMember({"auto", "enu", "ned", "ecef", "llh"}))
        ->capture_default_str();
  }
  app.callback([a] { run_evaluate(*a); });
}

const bool registered_evaluate = register_command(
    {"evaluate", "Evaluate trajectories against a reference: metrics table, JSON, plots, KML",
     &setup_evaluate});

}  // namespace
}  // namespace plnav::cli
