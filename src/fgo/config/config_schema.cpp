// The one declaration of every `plnav fuse` run-file key (docs/fgo.md "Run file keys" is
// generated from it). Add a key here, in one line: see "How to add a key" in
// plnav/core/yaml_reader.hpp.
#include <array>
#include <cmath>
#include <filesystem>

#include <fmt/format.h>

#include "config_keys.hpp"
#include "plnav/core/constants.hpp"
#include "plnav/core/limits.hpp"
#include "plnav/core/schema.hpp"
#include "plnav/core/table.hpp"
#include "plnav/fgo/config.hpp"
#include "plnav/gnss/ls_epoch.hpp"
#include "plnav/gnss/receiver_class.hpp"
#include "plnav/imu/imu_data.hpp"

namespace plnav::fgo::fuse_keys {

using schema::Custom;
using schema::number_node;
using yaml::between;
using yaml::nonneg;
using yaml::positive;
using yaml::Range;
using yaml::zero_or;
namespace iu = imu_units;

/// Range of solver.position_cov_scale (FgoOptions::validate's upper limit); below 1e-6 a fix
/// would claim a millionth of its stated variance (1e-300 overflowed the weights).
constexpr double kMinPositionCovScale = 1e-6;
constexpr double kMaxPositionCovScale = 1e6;
/// Smallest prior bias sigmas: 1e-6 deg/h and 1e-6 mg, far below the bias stability of any
/// strategic-grade gyro (~1e-4 deg/h) or accelerometer (~1e-3 mg).
constexpr double kMinGyroBiasSigma_deg_h = 1e-6;
constexpr double kMinAccelBiasSigma_mg = 1e-6;
/// Smallest standstill thresholds (std of the IMU over the static window): 1e-6 m/s^2 and
/// 1e-9 rad/s, below the quantisation of any navigation IMU, so a quiet IMU can pass them.
constexpr double kMinStandstillAccelStd_m_s2 = 1e-6;
constexpr double kMinStandstillGyroStd_rad_s = 1e-9;

// --- Conversions of the keys documented in data-sheet units (SI stored) ----------------------
double deg_of_rad(double x) {
  return x * kRadToDeg;
}
double rad_of_deg(double x) {
  return x * kDegToRad;
}

/// solver.position_whitening: {tau_s, interval_s}. The fixes' errors as a first-order
/// Gauss-Markov process (correlation time tau_s, fixes every interval_s): consecutive errors are
/// AR(1) with rho = exp(-interval_s / tau_s), and the mean of N >> tau/interval of them has the
/// variance sigma^2 / N * (1 + rho) / (1 - rho). White position factors claim sigma^2 / N, so the
/// covariances are inflated by that factor (position_whitening_scale): as if only
/// N (1 - rho) / (1 + rho) fixes were independent. Returns the effective position_cov_scale.
double whitening_scale(const yaml::Reader& r, const YAML::Node& n) {
  if (!n.IsMap()) r.fail_key(n, "position_whitening", "must be a map {tau_s, interval_s}");
  const yaml::Reader w = r.at("position_whitening");
  w.check_keys(n, {"tau_s", "interval_s"});
  const double tau_s = w.number(w.require(n, "tau_s"), "tau_s",
                                between(limits::kMinWindow_s, limits::kMaxDuration_s), "s");
  const double dt_s = w.number(w.require(n, "interval_s"), "interval_s",
                               {limits::kMinNodeInterval_s, limits::kMaxDuration_s}, "s");
  const double scale = position_whitening_scale(tau_s, dt_s);
  if (!(scale <= kMaxPositionCovScale))
    w.fail_key(n, "tau_s",
               fmt::format("tau_s / interval_s = {:g} inflates the covariances by {:g}, above "
                           "the {:g} position_cov_scale allows",
                           tau_s / dt_s, scale, kMaxPositionCovScale));
  return scale;
}

void positions_section(schema::Visitor& v, FuseConfig& c) {
  PositionReadOptions& po = c.positions_read;
  const Range sigma = nonneg(limits::kMaxPositionSigma_m);
  v.when(c.coupling == Coupling::kLoose, [&] {
    v.path("file", c.positions_file, "`plnav ls` CSV, RTKLIB .pos or plain CSV (docs/io.md)");
    // One word sets the reader and, for enu|ned|ecef|llh, the frame of a plain table.
    v.custom(
        "format",
        {"", "`auto`, `plnav_ls`, `rtklib_pos`, `plain_csv`, `enu`, `ned`, `ecef`, `llh`",
         "file format: `plain_csv` takes the frame from the header's column names (ECEF, LLH, "
         "ENU or NED; docs/io.md); `enu`, `ned`, `ecef`, `llh` read a plain table in that frame "
         "(headerless with the default map, or with `columns`)",
         [&po](const yaml::Reader& r, const YAML::Node& map, const YAML::Node&) {
           const std::string f = r.choice(
               map, "format", "auto",
               {"auto", "plnav_ls", "rtklib_pos", "plain_csv", "enu", "ned", "ecef", "llh"});
           po.format = f == "plnav_ls"     ? PositionFormat::kPlnavLs
                       : f == "rtklib_pos" ? PositionFormat::kRtklibPos
                       : f == "plain_csv"  ? PositionFormat::kPlainCsv
                                           : PositionFormat::kAuto;
           if (const auto frame = parse_position_frame(f)) {
             po.format = PositionFormat::kPlainCsv;
             po.layout.frame = *frame;
           }
         },
         [&po] {
           const PositionFrame fr = po.layout.frame;
           const std::string w = fr != PositionFrame::kFromHeader          ? position_frame_name(fr)
                                 : po.format == PositionFormat::kPlnavLs   ? "plnav_ls"
                                 : po.format == PositionFormat::kRtklibPos ? "rtklib_pos"
                                 : po.format == PositionFormat::kPlainCsv  ? "plain_csv"
                                                                           : "auto";
           return std::optional<YAML::Node>(YAML::Node(w));
         },
         "`auto`"});
    v.custom(
        "columns",
        {"", "0-based integers in [0, 999]",
         "column map of a headerless (or unrecognised) table, `{time: 0, [week: W,] position: "
         "[1, 2, 3][, sigma: [a, b, c]]}`, coordinates in the frame's axis order (ENU e,n,u; NED "
         "n,e,d; ECEF x,y,z; LLH lat,lon,h); needs a frame in `format` (docs/io.md \"Column map\")",
         [&po](const yaml::Reader& r, const YAML::Node&, const YAML::Node& cols) {
           if (!cols.IsMap())
             r.fail_key(cols, "columns",
                        "must be a map {time, [week,] position: [a, b, c][, sigma: [a, b, c]]}");
           const yaml::Reader rc = r.at("columns");
           rc.check_keys(cols, {"time", "week", "position", "sigma"});
           PositionColumns pc;
           pc.time = static_cast<int>(rc.integer(cols, "time", 0, 0, 999));
           pc.week = static_cast<int>(rc.integer(cols, "week", -1, 0, 999));
           for (const char* k : {"position", "sigma"})
             if (cols[k] && rc.numbers(cols[k], 3, k).size() == 3)  // a list of 3, then integers
               for (int i = 0; i < 3; ++i)
                 (k[0] == 'p' ? pc.position : pc.sigma)[static_cast<size_t>(i)] =
                     static_cast<int>(rc.integer(cols[k][i], k, 0, 999));
           po.layout.columns = pc;
         },
         [&po]() -> std::optional<YAML::Node> {
           if (!po.layout.columns) return std::nullopt;
           const PositionColumns& pc = *po.layout.columns;
           YAML::Node n(YAML::NodeType::Map);
           n.SetStyle(YAML::EmitterStyle::Flow);
           n["time"] = std::to_string(pc.time);
           if (pc.week >= 0) n["week"] = std::to_string(pc.week);
           for (const auto& [k, cols] : {std::pair{"position", pc.position}, {"sigma", pc.sigma}}) {
             if (cols[0] < 0) continue;
             YAML::Node s(YAML::NodeType::Sequence);
             s.SetStyle(YAML::EmitterStyle::Flow);
             for (int x : cols)
               s.push_back(std::to_string(x));
             n[k] = s;
           }
           return std::optional<YAML::Node>(n);
         },
         "none"});
    v.choice("time", po.layout.time,
             {{"auto", PositionTimeScale::kAuto},
              {"gps_s", PositionTimeScale::kGpsSeconds},
              {"week_tow", PositionTimeScale::kGpsWeekTow},
              {"unix_utc_s", PositionTimeScale::kUnixUtc}},
             "time scale of the time column(s): `auto` (the header's; GPS s with a column map), "
             "`gps_s`, `week_tow` (two columns), `unix_utc_s` (POSIX UTC, leap seconds added)");
    v.number("time_offset_s", po.layout.time_offset_s, {-1e10, 1e10}, "s",
             "added to every epoch's GPS time after the time-scale conversion, any format");
    v.choice("separator", po.layout.separator,
             {{"auto", Separator::kAuto},
              {"comma", Separator::kComma},
              {"tab", Separator::kTab},
              {"space", Separator::kSpace}},
             "field separator of a column-mapped table (`space`: runs of blanks)");
    v.choice("header", po.layout.header, {{"auto", HeaderMode::kAuto}, {"none", HeaderMode::kNone}},
             "column-mapped table: `auto` skips a first line without numbers; `none`: every line "
             "is data");
    v.int_list("keep_quality", po.keep_quality, -1000000, 1000000,
               "keep only these qualities (RTKLIB Q: 1 fixed, 2 float, ...; [] = all); dropped "
               "epochs counted");
    v.int_list("skip_quality", po.skip_quality, -1000000, 1000000,
               "drop these qualities (after keep_quality)");
    v.custom("origin_llh", {"deg, deg, m", kLlhRange,
                            "origin of a local ENU/NED plain CSV or `format: enu`/`ned` table",
                            [&po](const yaml::Reader& r, const YAML::Node& map, const YAML::Node&) {
                              const Eigen::Vector3d o = read_llh(r, map, "origin_llh");
                              po.local_origin = Llh{o.x(), o.y(), o.z()};
                            },
                            [&po]() -> std::optional<YAML::Node> {
                              if (!po.local_origin) return std::nullopt;
                              const Llh& o = *po.local_origin;
                              return vec3_node({o.lat_deg, o.lon_deg, o.h_m});
                            }});
  });
  v.custom("chi2_flagged",
           {"", "`use`, `skip`, `downweight`",
            "`plnav ls` rows flagged by the χ² test: `use` (LS covariance), `skip`, `downweight` "
            "(covariance × 10); the same option as `plnav run`'s `ls.chi2_flagged` and `plnav "
            "evaluate --chi2-flagged` (docs/io.md \"χ²-flagged epochs\"); the log counts them. "
            "Also the LS start values of a tight run",
            [&po](const yaml::Reader& r, const YAML::Node& map, const YAML::Node&) {
              po.chi2_flagged = read_flagged_epochs_key(r, map, "chi2_flagged", po.chi2_flagged);
            },
            [&po] { return std::optional<YAML::Node>(YAML::Node(to_string(po.chi2_flagged))); }});
  v.when(c.coupling == Coupling::kLoose, [&] {
    v.number("max_pdop", po.max_pdop, nonneg(), "",
             "> 0: `plnav ls` rows with a larger `pdop` are skipped and counted, as `plnav ls "
             "--max-pdop` leaves them out; needs a `plnav ls` CSV (other formats have no PDOP: an "
             "error). 0 (off) by default: the LS covariance already grows with the geometry (σ ∝ "
             "PDOP), so the smoother weights a poor-geometry fix down by itself; a cap throws the "
             "fix away, which only pays when the LS covariance cannot be trusted (e.g. exactly "
             "determined 4-signal fixes with PDOP in the tens, whose residuals no χ² test checks)");
    v.custom("withhold",
             withhold_key(c.withhold,
                          "`[{start_s, duration_s}, ...]`: the fixes in [start_s, start_s + "
                          "duration_s) after the file's first epoch with a position (before the "
                          "quality filters) are withheld from the smoother and scored against the "
                          "output, in total and per window (\"Withheld windows\")"));
    v.number("start_s", c.positions_start_s, nonneg(limits::kMaxDuration_s), "s",
             "use only epochs this long after the file's first epoch with a position, before the "
             "quality filters (closed: [start_s, end_s]; \"Withheld windows\")");
    v.number("end_s", c.positions_end_s, nonneg(limits::kMaxDuration_s), "s",
             "use only epochs up to this long after the file's first epoch (0 = to the end)");
    v.number("sigma_h_m", c.positions_sigma_h_m, sigma, "m",
             "0: sigmas from the file; else replace the file covariance by diag(h², h², u²) ENU, "
             "0 or in [1e-4, 1e4] m. `sigma_h_m: 0` takes both sigmas from the file, so "
             "`sigma_u_m > 0` needs `sigma_h_m > 0` (error otherwise)");
    v.number("sigma_u_m", c.positions_sigma_u_m, sigma, "m",
             "vertical sigma of that override; 0 with `sigma_h_m` set means u = h");
  });
}

void prior_section(schema::Visitor& v, PriorSigmas& p) {
  v.number("position_m", p.position_m,
           between(limits::kMinPositionSigma_m, limits::kMaxPositionSigma_m), "m",
           "x0 position sigma per axis");
  v.number("velocity_m_s", p.velocity_m_s,
           between(limits::kMinVelocitySigma_m_s, limits::kMaxSpeed_m_s), "m/s",
           "x0 velocity sigma");
  v.scaled("roll_pitch_deg", p.roll_pitch_rad, {rad_of_deg, deg_of_rad},
           between(limits::kMinAngleSigma_deg, 180.0), "deg", "x0 tilt sigma");
  v.scaled("yaw_deg", p.yaw_rad, {rad_of_deg, deg_of_rad},
           between(limits::kMinAngleSigma_deg, 360.0), "deg", "x0 heading sigma");
  v.scaled("gyro_bias_deg_h", p.gyro_bias_rad_s,
           {iu::rad_s_from_deg_h, inverse<iu::rad_s_from_deg_h>},
           between(kMinGyroBiasSigma_deg_h, limits::kMaxGyro_rad_s * kRadToDeg * 3600.0), "deg/h",
           "x0 gyro bias sigma");
  v.scaled("accel_bias_mg", p.accel_bias_m_s2, {iu::m_s2_from_mg, inverse<iu::m_s2_from_mg>},
           between(kMinAccelBiasSigma_mg, limits::kMaxAccel_m_s2 / iu::m_s2_from_mg(1.0)), "mg",
           "x0 accel bias sigma");
}

void init_section(schema::Visitor& v, FuseConfig& c) {
  AutoInitOptions& ai = c.auto_init;
  // A window below 1 ms holds no IMU sample; 1e-300 s made the quiet-time loop of
  // initial_state step ~6e300 times (limits::kMinWindow_s).
  const Range window = between(limits::kMinWindow_s, limits::kMaxDuration_s);
  v.choice("mode", c.init_mode,
           {{"auto", InitMode::kAuto},
            {"config", InitMode::kConfig},
            {"reference", InitMode::kReference}},
           "`auto`, `config` (`rpy_deg`, `velocity_ned_m_s`, and `llh_deg_m` or the first fix) "
           "or `reference`");
  v.custom("llh_deg_m",
           llh("llh_deg_m", c.init_llh,
               "antenna position at the first epoch (`config`); absent: the first fix inside the "
               "IMU span (a local-frame user has no LLH start; the log says `config (position from "
               "the first fix, ...)`)",
               &c.init_llh_given));
  v.vec3("velocity_ned_m_s", c.init_vel_ned_m_s, {-limits::kMaxSpeed_m_s, limits::kMaxSpeed_m_s},
         "m/s", "velocity at the first epoch (`config`)");
  v.vec3("rpy_deg", c.init_rpy_deg, {-360.0, 360.0}, "deg",
         "roll, pitch, yaw w.r.t. NED (`config`)");
  v.path("reference_file", c.reference_file,
         "trajectory with attitude (`reference`, read_trajectory)");
  v.number("static_window_s", ai.static_window_s, window, "s", "leveling span (`auto`)");
  v.number("min_displacement_m", ai.min_displacement_m, positive(limits::kMaxInitOffset_m), "m",
           "fixes this far from the start give the heading (`auto`); a run that never moves this "
           "far has no observable heading (init warning, end-of-run trust warning); indoors e.g. "
           "0.5");
  v.number("standstill_accel_std_m_s2", ai.standstill_accel_std_m_s2,
           between(kMinStandstillAccelStd_m_s2, 100.0), "m/s^2",
           "standstill if the specific-force std is below (`auto`)");
  v.number("standstill_gyro_std_rad_s", ai.standstill_gyro_std_rad_s,
           between(kMinStandstillGyroStd_rad_s, 10.0), "rad/s",
           "standstill if the rate std (and mean) is below (`auto`)");
  v.number("fit_window_s", ai.fit_window_s, between(limits::kMinWindow_s, 3600.0), "s",
           "moving start: fit span over the first fixes (`auto`)");
  v.number("max_tilt_deg", ai.max_tilt_deg, positive(180.0), "deg",
           "mounting check: specific force at most this far from body -z");
  v.custom("heading_deg",
           {"deg", "[-360, 360]",
            "heading (from north) of a receiver that never moves `min_displacement_m` (`auto`, "
            "static start; sigma `prior.yaw_deg`); absent: the heading is left loose (0, sigma 60 "
            "deg)",
            [&ai](const yaml::Reader& r, const YAML::Node& map, const YAML::Node&) {
              ai.heading_deg =
                  r.number(map, "heading_deg", 0.0, yaml::between(-360.0, 360.0), "deg");
            },
            [&ai]() -> std::optional<YAML::Node> {
              if (std::isnan(ai.heading_deg)) return std::nullopt;
              return number_node(ai.heading_deg);
            },
            "none"});
}

void solver_section(schema::Visitor& v, FuseConfig& c) {
  FgoOptions& o = c.fgo;
  const Range span = between(limits::kMinWindow_s, limits::kMaxDuration_s);
  v.number("gate_sigma", o.gate_sigma, nonneg(1e6), "sigma",
           "outlier gate (Mahalanobis, vs the IMU prediction); 0 = height check only");
  v.number("gate_accel_sigma_m_s2", o.gate_accel_sigma_m_s2, positive(limits::kMaxAccel_m_s2),
           "m/s^2", "growth of the gate's prediction covariance");
  v.custom(
      "mode",
      {"", "`batch`, `fixed-lag`, `[batch, fixed-lag]`",
       "`batch`, `fixed-lag`, or `[batch, fixed-lag]`: both from the same start, the fixed "
       "lag to `<stem>_fixed_lag<ext>` (\"Batch and fixed lag in one run\"); `--mode` "
       "overrides",
       [&c](const yaml::Reader& r, const YAML::Node&, const YAML::Node& m) {
         const std::initializer_list<std::string_view> solvers = {"batch", "fixed-lag"};
         if (m.IsSequence()) {
           if (m.size() != 2 || r.choice(m[0], "mode", solvers) == r.choice(m[1], "mode", solvers))
             r.fail_key(m, "mode", "a list must name both solvers: [batch, fixed-lag]");
           c.mode = "batch";
           c.mode_both = true;
         } else {
           c.mode = r.choice(m, "mode", solvers);
           c.mode_both = false;
         }
       },
       [&c] {
         if (!c.mode_both) return std::optional<YAML::Node>(YAML::Node(c.mode));
         YAML::Node list(YAML::NodeType::Sequence);
         list.SetStyle(YAML::EmitterStyle::Flow);
         list.push_back("batch");
         list.push_back("fixed-lag");
         return std::optional<YAML::Node>(list);
       },
       "`batch`"});
  loss_key(v, o.loss, "robust loss on position factors");
  v.number("loss_scale", o.loss_scale, between(kMinSigmaScale, kMaxSigmaScale), "sigma",
           "robust-loss threshold (whitened)");
  v.number("position_cov_scale", o.position_cov_scale,
           between(kMinPositionCovScale, kMaxPositionCovScale), "",
           "multiplies every position covariance (printed: the value that runs, also when "
           "`position_whitening` set it)");
  v.custom("position_whitening",
           {"s", "tau_s in [0.001, 604800], interval_s in [0.001, 604800]",
            "`{tau_s, interval_s}`: time-correlated fixes: sets `position_cov_scale` to "
            "(1+ρ)/(1−ρ), ρ = exp(−interval_s/tau_s) (AR(1) variance of the mean); not with "
            "`position_cov_scale`. `plnav run` experiments default to the receiver class's AR(1) "
            "factor (`ublox`: τ 15 s at 1 Hz, 30.0; docs/run.md)",
            [&o](const yaml::Reader& r, const YAML::Node& map, const YAML::Node& w) {
              // The whitening model sets the scale itself: both keys would be ambiguous.
              if (map["position_cov_scale"])
                r.fail_key(w, "position_whitening",
                           "sets position_cov_scale itself: give position_cov_scale or "
                           "position_whitening, not both");
              o.position_cov_scale = whitening_scale(r, w);
            },
            [] { return std::optional<YAML::Node>(); }, "off"});
  v.integer("window_nodes", o.window_nodes, 2, 100000, "nodes", "fixed-lag window");
  v.integer("window_iterations", o.window_iterations, 1, 10000, "",
            "LM iterations per fixed-lag update");
  // Below kMinNodeInterval_s the node count explodes (1e-9 s asked for GBs of nodes).
  v.number("max_node_interval_s", o.max_node_interval_s,
           {limits::kMinNodeInterval_s, limits::kMaxDuration_s}, "s",
           "extra nodes inside position outages (below 1 ms the node count explodes)");
  v.number("max_imu_gap_s", o.max_imu_gap_s, span, "s",
           "longer IMU gaps are bridged (mean of the two samples) and reported");
  v.number("max_imu_gap_error_s", o.max_imu_gap_error_s, span, "s", "longer IMU gaps are an error");
  v.boolean("earth_rotation", o.earth_rotation, "Earth-rotation terms in the IMU factor");
  v.integer("max_iterations", o.max_iterations, 1, 100000, "", "batch LM iterations");
  v.boolean("compute_covariance", o.compute_covariance, "position std (batch)");
  // 0: off; else at least 1 s (a chunk holds a few fixes; 1e-300 s would loop per chunk).
  v.number("warm_start_chunk_s", o.warm_start_chunk_s, zero_or(1.0, limits::kMaxDuration_s), "s",
           "batch warm start: solve chunks of this length first (\"Batch scale\"); 0 = off");
  v.integer("warm_start_max_iterations", o.warm_start_max_iterations, 1, 100000, "",
            "LM iterations per warm-start chunk");
  v.boolean("keep_imu_samples", o.keep_imu_samples,
            "keep the raw IMU samples in each preintegration (only "
            "`Preintegration::repropagate` reads them; same answer)");
  v.integer("build_threads", o.build_threads, 0, FgoOptions::kMaxBuildThreads, "",
            "threads of the batch preintegration build (0 = the hardware's); same bytes as 1");
}

void output_section(schema::Visitor& v, FuseConfig& c) {
  v.boolean("imu_rate", c.output_imu_rate,
            "write states at every IMU sample (propagated from nodes)");
  v.custom("at",
           {"", "`nodes`, `positions`, `imu` or a path",
            "`nodes`, `positions` (every position epoch, withheld ones included), `imu` (= "
            "`imu_rate`), or a FILE of GPS times (first column, one per line, strictly increasing)",
            [&c](const yaml::Reader& r, const YAML::Node&, const YAML::Node& at) {
              const std::string w = r.string(at, "at");
              c.output_at = w == "nodes"       ? OutputAt::kNodes
                            : w == "positions" ? OutputAt::kPositions
                            : w == "imu"       ? OutputAt::kImu
                                               : OutputAt::kFile;
              if (c.output_at == OutputAt::kFile) c.output_at_file = file_of(r, at, "at");
              if (c.output_at == OutputAt::kImu) c.output_imu_rate = true;
            },
            [&c] {
              return std::optional<YAML::Node>(
                  YAML::Node(c.output_at == OutputAt::kNodes       ? std::string("nodes")
                             : c.output_at == OutputAt::kPositions ? std::string("positions")
                             : c.output_at == OutputAt::kImu       ? std::string("imu")
                                                                   : c.output_at_file));
            }});
  v.choice("fixed_lag", c.output_fixed_lag,
           {{"causal", FixedLagOutput::kCausal},
            {"lagged", FixedLagOutput::kLagged},
            {"both", FixedLagOutput::kBoth}},
           "fixed lag only: `causal` (state at its own time, data up to it), `lagged` (each node "
           "as it left the window; latency printed), `both` (causal to `--out`, lagged to "
           "`<stem>_lagged<ext>`; with `solver.mode: [batch, fixed-lag]` the fixed lag's names of "
           "\"Batch and fixed lag in one run\")");
}

}  // namespace plnav::fgo::fuse_keys

namespace plnav::fgo {

void fuse_schema(schema::Visitor& v, FuseConfig& c) {
  using namespace fuse_keys;
  v.section("imu", [&] { imu_section(v, c); });
  v.section("noise", [&] { noise_section(v, c.fgo.noise); });
  v.vec3("lever_arm_frd_m", c.fgo.lever_arm_frd_m,
         {-limits::kMaxLeverArm_m, limits::kMaxLeverArm_m}, "m",
         "IMU centre -> antenna, FRD body. `plnav fuse` defaults to `[0,0,0]` (a user's rig has "
         "no known lever arm: measure and give yours); `plnav run`'s experiments default to the "
         "paper's rover, `[0, 0, -0.1249]` m (antenna 0.1249 m above the IMU centre, the "
         "simulator's default; docs/run.md). The same key, unit and check in both");
  v.section("positions", [&] { positions_section(v, c); });
  v.section("prior", [&] { prior_section(v, c.fgo.prior); });
  v.section("init", [&] { init_section(v, c); });
  v.section("solver", [&] { solver_section(v, c); });
  v.section("output", [&] { output_section(v, c); });
  fuse_keys::tight_sections(v, c);
}

std::string fuse_keys_markdown(bool tight) {
  FuseConfig d = documented_fuse_defaults();
  schema::Catalogue cat;
  fuse_schema(cat, d);
  return cat.markdown([tight](const std::string& path) {
    const bool tc =
        path == "coupling" || path.rfind("gnss.", 0) == 0 || path.rfind("tight.", 0) == 0;
    return tc == tight;
  });
}

}  // namespace plnav::fgo
