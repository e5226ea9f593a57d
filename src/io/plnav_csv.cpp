// Parsers of the CSV files plnav writes (ls, trajectory) and of the plain user CSV, and the
// detection of a file's kind. Column sets: docs/io.md.

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <optional>

#include <Eigen/Eigenvalues>

#include "formats.hpp"
#include "plnav/core/error.hpp"
#include "plnav/core/geodesy.hpp"
#include "plnav/core/limits.hpp"
#include "plnav/core/text.hpp"
#include "plnav/io/positions.hpp"
#include "plnav/io/truth.hpp"

namespace plnav::io_detail {

namespace {

GpsTime week_tow(const TableRow& r, int cw, int ct, const std::string& path) {
  return week_tow_time(path, r.line(), r.num(cw), r.num(ct));
}

// All of cols blank -> false; all present -> true, values in out; a mix -> InputError.
template <int N>
bool group(const TableRow& r, const int (&cols)[N], double* out, const char* what) {
  int present = 0;
  for (int k = 0; k < N; ++k)
    if (cols[k] >= 0 && !r.blank(cols[k])) ++present;
  if (present == 0) return false;
  if (present != N) r.fail(fmt::format("{}: some fields are empty, others not", what));
  for (int k = 0; k < N; ++k)
    out[k] = r.num(cols[k]);
  return true;
}

// The `plnav ls` CSV carries the position twice (x/y/z and lat/lon/h). They must agree: swapped
// or stale columns are found here, not as a trajectory kilometres away. Tolerance 5 cm: plnav
// writes 1e-4 m and 1e-9 deg (0.1 mm), a hand-edited file with 7 decimals of a degree (1.1 cm)
// still passes; a column error is kilometres.
constexpr double kLlhAgree_m = 0.05;

void check_llh_agrees(const TableRow& r, const double (&llh)[3], const Eigen::Vector3d& p_ecef_m) {
  if (std::abs(llh[0]) > limits::kMaxAbsLatitude_deg ||
      std::abs(llh[1]) > limits::kMaxAbsLongitude_deg)
    r.fail(fmt::format("lat/lon ({}, {}) deg out of range", llh[0], llh[1]));
  const double d = (ecef_from_llh(Llh{llh[0], llh[1], llh[2]}) - p_ecef_m).norm();
  if (d > kLlhAgree_m)
    r.fail(
        fmt::format("x_m,y_m,z_m and lat_deg,lon_deg,h_m disagree by {:.6g} m (> {} m): "
                    "swapped or edited columns?",
                    d, kLlhAgree_m));
}

template <int N>
bool all_found(const int (&cols)[N]) {
  for (int c : cols)
    if (c < 0) return false;
  return true;
}

// An explicit frame or time scale must be what the header's column names say.
void check_header_layout(const TableHeader& h, const PositionLayout& l, PositionFrame found,
                         bool gps_s) {
  if (l.frame != PositionFrame::kFromHeader && l.frame != found)
    throw InputError(h.path(), h.line(),
                     fmt::format("{} {} but the header's position columns are {} (a header "
                                 "decides; or drop the header and give {})",
                                 l.names.format, position_frame_name(l.frame),
                                 position_frame_name(found), l.names.columns));
  const PositionTimeScale ts =
      gps_s ? PositionTimeScale::kGpsSeconds : PositionTimeScale::kGpsWeekTow;
  if (l.time != PositionTimeScale::kAuto && l.time != ts)
    throw InputError(h.path(), h.line(),
                     fmt::format("{} {} but the header's time columns are {} (gps_s or week,tow "
                                 "by name; another time scale needs {})",
                                 l.names.time, position_time_name(l.time), position_time_name(ts),
                                 l.names.columns));
}

}  // namespace

void check_covariance(const std::string& path, long line, const Eigen::Matrix3d& c) {
  if (!c.allFinite() || (c - c.transpose()).cwiseAbs().maxCoeff() > 1e-9 * c.cwiseAbs().maxCoeff())
    throw InputError(path, line, "covariance is not symmetric and finite");
  for (int k = 0; k < 3; ++k) {
    if (!(c(k, k) > 0.0))
      throw InputError(
          path, line,
          fmt::format("covariance is not positive definite (variance {:.3g} m^2)", c(k, k)));
    const double s = std::sqrt(c(k, k));
    if (!(s >= limits::kMinPositionSigma_m && s <= limits::kMaxPositionSigma_m))
      throw InputError(path, line,
                       fmt::format("position sigma {:.6g} m outside [{:g}, {:g}] m", s,
                                   limits::kMinPositionSigma_m, limits::kMaxPositionSigma_m));
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(c, Eigen::EigenvaluesOnly);
  if (!(es.eigenvalues().minCoeff() > 0.0))
    throw InputError(
        path, line,
        fmt::format("covariance is not positive definite (smallest eigenvalue {:.3g} m^2)",
                    es.eigenvalues().minCoeff()));
}

void check_position(const std::string& path, long line, const Eigen::Vector3d& p_ecef_m) {
  // |r| first: llh_from_ecef of the origin or of 1e200 m is no height worth printing.
  const double r = p_ecef_m.norm();
  const bool near_earth = p_ecef_m.allFinite() && r > 6.0e6 && r < 7.0e6;
  const double h = near_earth ? llh_from_ecef(p_ecef_m).h_m : 0.0;
  if (!near_earth || !(h >= limits::kMinHeight_m && h <= limits::kMaxHeight_m))
    throw InputError(
        path, line,
        fmt::format("position ({:.6g}, {:.6g}, {:.6g}) m ECEF is {} the ellipsoid (allowed "
                    "heights {:g}..{:g} m): a unit, column or origin error?",
                    p_ecef_m.x(), p_ecef_m.y(), p_ecef_m.z(),
                    near_earth ? fmt::format("{:.6g} m from", h) : std::string("far from"),
                    limits::kMinHeight_m, limits::kMaxHeight_m));
}

size_t first_content_line(const TextLines& t) {
  for (size_t i = 0; i < t.lines.size(); ++i)
    if (!is_comment_line(t.lines[i])) return i;
  throw InputError(t.path, 0, "no content lines");
}

FileKind detect_kind(const TextLines& t, const LayoutOptionNames& names) {
  for (const std::string& l : t.lines) {  // RTKLIB: '%' comments before any data
    if (is_blank(l)) continue;
    if (l[0] == '%') return FileKind::kRtklibPos;
    break;
  }
  const size_t i = first_content_line(t);
  const std::string& l = t.lines[i];
  // A headerless RTKLIB .pos starts with a GPST date.
  const auto tok = split(l, " \t", true);
  if (tok.size() >= 13 && tok[0].find('/') != std::string_view::npos) return FileKind::kRtklibPos;
  for (std::string_view f : split_fields(trim(l), detect_separator(trim(l)))) {
    double x = 0.0;  // numbers in the first line: no header at all
    if (parse_double(f, x) == FieldStatus::kOk)
      throw InputError(t.path, static_cast<long>(i) + 1, missing_header_message(t, i, names));
  }
  const TableHeader h(t.path, static_cast<long>(i) + 1, l);
  if (h.find("status") >= 0 && h.find("gdop") >= 0) return FileKind::kLsCsv;
  if (h.find("roll_deg") >= 0 && h.find("std_n_m") >= 0 && h.find("vn_m_s") >= 0)
    return FileKind::kTrajectoryCsv;
  if (is_truth_csv_header(l)) return FileKind::kTruthCsv;
  auto has_time = [](const TableHeader& x) {
    return x.find_any({"gps_s", "gps_seconds"}) >= 0 || x.find_any({"week", "gps_week"}) >= 0;
  };
  if (has_time(h)) return FileKind::kPlainCsv;
  try {  // a tab- or space-separated plain file
    if (has_time(TableHeader(t.path, static_cast<long>(i) + 1, l, Separator::kAuto)))
      return FileKind::kPlainCsv;
  } catch (const InputError&) {  // numbers in the line: not a header; decided below
  }
  throw InputError(t.path, static_cast<long>(i) + 1, missing_header_message(t, i, names));
}

std::vector<FileEpoch> parse_ls_csv(const TextLines& t, ParseStats& st, FlaggedEpochs flagged,
                                    double max_pdop) {
  const size_t hi = first_content_line(t);
  const TableHeader h(t.path, static_cast<long>(hi) + 1, t.lines[hi]);
  const int cw = h.require("gps_week"), ct = h.require("gps_tow_s"), cs = h.require("status");
  const int cp[3] = {h.require("x_m"), h.require("y_m"), h.require("z_m")};
  const int cc[6] = {h.find("cxx"), h.find("cyy"), h.find("czz"),
                     h.find("cxy"), h.find("cxz"), h.find("cyz")};
  const int cd[3] = {h.find("pdop"), h.find("hdop"), h.find("vdop")};
  const int cl[3] = {h.find("lat_deg"), h.find("lon_deg"), h.find("h_m")};
  std::vector<FileEpoch> out;
  TimeOrder order;
  for (size_t i = hi + 1; i < t.lines.size(); ++i) {
    if (is_comment_line(t.lines[i])) continue;
    ++st.data_lines;
    const TableRow r = h.row(static_cast<long>(i) + 1, t.lines[i]);
    const std::string status = lower(r.text(cs));
    const bool is_flagged = status == "chi2_flagged";
    if (status != "ok" && !is_flagged) {
      // A failed epoch: its numbers may be NaN or empty. Counted skip.
      ++st.skipped_status;
      continue;
    }
    FileEpoch e;
    e.line = r.line();
    e.time = week_tow(r, cw, ct, t.path);
    order.check(t.path, r.line(), e.time);
    if (!st.first_position_time) st.first_position_time = e.time;
    e.p_ecef_m = Eigen::Vector3d(r.num(cp[0]), r.num(cp[1]), r.num(cp[2]));
    check_position(t.path, r.line(), e.p_ecef_m);
    double llh[3];
    if (all_found(cl) && group(r, cl, llh, "lat/lon/h")) check_llh_agrees(r, llh, e.p_ecef_m);
    double c[6];
    if (all_found(cc) && group(r, cc, c, "covariance")) {
      e.cov_ecef_m2 << c[0], c[3], c[4], c[3], c[1], c[5], c[4], c[5], c[2];
      check_covariance(t.path, r.line(), e.cov_ecef_m2);
      e.has_cov = e.has_std = true;
      e.std_enu_m = cov_enu_from_ecef(e.cov_ecef_m2, e.p_ecef_m).diagonal().cwiseSqrt();
    }
    double d[3];
    if (all_found(cd) && group(r, cd, d, "dop")) {
      e.pdop = d[0], e.hdop = d[1], e.vdop = d[2];
      e.has_dop = true;
    }
    if (max_pdop > 0.0) {
      if (!e.has_dop)
        throw InputError(t.path, r.line(), "a PDOP limit is set but the row has no pdop");
      if (e.pdop > max_pdop) {
        ++st.skipped_pdop;
        continue;
      }
    }
    if (is_flagged) {
      const double scale = st.flagged.take(flagged);
      if (scale == 0.0) continue;
      e.cov_ecef_m2 *= scale;
      e.cov_scale = scale;
      e.std_enu_m *= std::sqrt(scale);
    }
    out.push_back(e);
  }
  return out;
}

std::vector<FileEpoch> parse_trajectory_csv(const TextLines& t, ParseStats& st) {
  const size_t hi = first_content_line(t);
  const TableHeader h(t.path, static_cast<long>(hi) + 1, t.lines[hi]);
  const int cw = h.require("gps_week"), ct = h.require("gps_tow_s");
  const int cp[3] = {h.require("x_m"), h.require("y_m"), h.require("z_m")};
  const int cv[3] = {h.find("vx_m_s"), h.find("vy_m_s"), h.find("vz_m_s")};
  const int ca[3] = {h.find("roll_deg"), h.find("pitch_deg"), h.find("yaw_deg")};
  const int cb[6] = {h.find("ba_x_m_s2"),  h.find("ba_y_m_s2"),  h.find("ba_z_m_s2"),
                     h.find("bg_x_rad_s"), h.find("bg_y_rad_s"), h.find("bg_z_rad_s")};
  const int cs[3] = {h.find("std_e_m"), h.find("std_n_m"), h.find("std_u_m")};
  const int cc[3] = {h.find("clock_m"), h.find("clock_drift_m_s"), h.find("signals_used")};
  std::vector<FileEpoch> out;
  TimeOrder order;
  for (size_t i = hi + 1; i < t.lines.size(); ++i) {
    if (is_comment_line(t.lines[i])) continue;
    ++st.data_lines;
    const TableRow r = h.row(static_cast<long>(i) + 1, t.lines[i]);
    FileEpoch e;
    e.line = r.line();
    e.time = week_tow(r, cw, ct, t.path);
    order.check(t.path, r.line(), e.time);
    e.p_ecef_m = Eigen::Vector3d(r.num(cp[0]), r.num(cp[1]), r.num(cp[2]));
    check_position(t.path, r.line(), e.p_ecef_m);
    double g[6];
    if (all_found(cv) && group(r, cv, g, "velocity")) {
      e.v_ecef_m_s = Eigen::Vector3d(g[0], g[1], g[2]);
      e.has_velocity = true;
    }
    if (all_found(ca) && group(r, ca, g, "attitude")) {
      e.rpy_deg = Eigen::Vector3d(g[0], g[1], g[2]);
      e.has_attitude = true;
    }
    if (all_found(cb) && group(r, cb, g, "biases")) {
      e.ba_m_s2 = Eigen::Vector3d(g[0], g[1], g[2]);
      e.bg_rad_s = Eigen::Vector3d(g[3], g[4], g[5]);
      e.has_bias = true;
    }
    if (all_found(cs) && group(r, cs, g, "position std")) {
      if (!(g[0] > 0 && g[1] > 0 && g[2] > 0)) r.fail("position std must be > 0");
      e.std_enu_m = Eigen::Vector3d(g[0], g[1], g[2]);
      e.has_std = e.has_cov = true;
      const Eigen::Matrix3d c_enu = e.std_enu_m.cwiseAbs2().asDiagonal();
      check_covariance(t.path, r.line(), c_enu);
      e.cov_ecef_m2 = cov_ecef_from_enu(c_enu, e.p_ecef_m);
    }
    if (all_found(cc) && group(r, cc, g, "clock")) {
      if (!(g[2] >= 0 && g[2] == std::floor(g[2]) && g[2] <= 1e6))
        r.fail("signals_used must be a count");
      e.clock_m = g[0], e.clock_drift_m_s = g[1];
      e.signals_used = static_cast<int>(g[2]);
      e.has_clock = true;
    }
    out.push_back(e);
  }
  return out;
}

PlainPositionColumns plain_position_columns(const TableHeader& h) {
  PlainPositionColumns p{
      {h.find_any({"x_m", "x"}), h.find_any({"y_m", "y"}), h.find_any({"z_m", "z"})},
      {h.find_any({"lat_deg", "lat"}), h.find_any({"lon_deg", "lon"}),
       h.find_any({"h_m", "h", "height_m"})},
      {h.find_any({"e_m", "east_m"}), h.find_any({"n_m", "north_m"}), h.find_any({"u_m", "up_m"})},
      {-1, -1, -1},
      PositionFrame::kFromHeader};
  p.c_ned[0] = p.c_enu[1], p.c_ned[1] = p.c_enu[0], p.c_ned[2] = h.find_any({"d_m", "down_m"});
  p.frame = all_found(p.cx)      ? PositionFrame::kEcef
            : all_found(p.cl)    ? PositionFrame::kLlh
            : all_found(p.c_enu) ? PositionFrame::kEnu
            : all_found(p.c_ned) ? PositionFrame::kNed
                                 : PositionFrame::kFromHeader;
  return p;
}

std::vector<FileEpoch> parse_plain_csv(const TextLines& t, ParseStats& st,
                                       const std::optional<Llh>& origin,
                                       const PositionLayout& layout) {
  const size_t hi = first_content_line(t);
  // Comma-separated if the header has a comma, else separated by runs of spaces/tabs.
  const TableHeader h(t.path, static_cast<long>(hi) + 1, t.lines[hi], Separator::kAuto);
  const int cgs = h.find_any({"gps_s", "gps_seconds"});
  const int cw = h.find_any({"week", "gps_week"});
  const int ct = h.find_any({"tow", "tow_s", "gps_tow_s"});
  if (cgs < 0 && (cw < 0 || ct < 0))
    throw InputError(t.path, h.line(), "time columns: need gps_s, or week and tow");
  const PlainPositionColumns pc = plain_position_columns(h);
  if (pc.frame == PositionFrame::kFromHeader)
    throw InputError(t.path, h.line(),
                     "position columns: need x_m,y_m,z_m (ECEF), lat_deg,lon_deg,h_m, "
                     "e_m,n_m,u_m (local ENU) or n_m,e_m,d_m (local NED)");
  check_header_layout(h, layout, pc.frame, cgs >= 0);
  const bool ecef = pc.frame == PositionFrame::kEcef, enu = pc.frame == PositionFrame::kEnu,
             ned = pc.frame == PositionFrame::kNed;
  const int(&cx)[3] = pc.cx;
  const int(&cl)[3] = pc.cl;
  const int(&c_enu)[3] = pc.c_enu;
  const int(&c_ned)[3] = pc.c_ned;
  LocalOrigin lo;
  if (enu || ned) lo = local_origin(t.path, h.line(), origin, enu ? "ENU" : "NED", layout.names);
  const Eigen::Vector3d& origin_ecef_m = lo.p_ecef_m;
  const Eigen::Matrix3d& R_ecef_enu = lo.R_ecef_enu;
  const int s_enu[3] = {h.find("sigma_e_m"), h.find("sigma_n_m"), h.find("sigma_u_m")};
  const int s_xyz[3] = {h.find("sigma_x_m"), h.find("sigma_y_m"), h.find("sigma_z_m")};
  const int s_hu[2] = {h.find("sigma_h_m"), h.find("sigma_u_m")};
  const int s_1[1] = {h.find("sigma_m")};
  const int cq = h.find_any({"quality", "q"});
  const int ca[3] = {h.find("roll_deg"), h.find("pitch_deg"), h.find("yaw_deg")};
  std::vector<FileEpoch> out;
  TimeOrder order;
  for (size_t i = hi + 1; i < t.lines.size(); ++i) {
    if (is_comment_line(t.lines[i])) continue;
    ++st.data_lines;
    const TableRow r = h.row(static_cast<long>(i) + 1, t.lines[i]);
    FileEpoch e;
    e.line = r.line();
    e.time = cgs >= 0 ? GpsTime::from_seconds(r.num(cgs)) : week_tow(r, cw, ct, t.path);
    if (cgs >= 0 && r.num(cgs) < 0) r.fail("gps_s must be >= 0");
    order.check(t.path, r.line(), e.time);
    if (ecef) {
      e.p_ecef_m = Eigen::Vector3d(r.num(cx[0]), r.num(cx[1]), r.num(cx[2]));
    } else if (enu) {
      const Eigen::Vector3d p_enu_m(r.num(c_enu[0]), r.num(c_enu[1]), r.num(c_enu[2]));
      e.p_ecef_m = origin_ecef_m + R_ecef_enu * p_enu_m;
    } else if (ned) {  // NED -> ENU: (n, e, d) -> (e, n, -d)
      const Eigen::Vector3d p_enu_m(r.num(c_ned[1]), r.num(c_ned[0]), -r.num(c_ned[2]));
      e.p_ecef_m = origin_ecef_m + R_ecef_enu * p_enu_m;
    } else {
      const double lat = r.num(cl[0]), lon = r.num(cl[1]);
      if (std::abs(lat) > limits::kMaxAbsLatitude_deg ||
          std::abs(lon) > limits::kMaxAbsLongitude_deg)
        r.fail("latitude/longitude out of range");
      e.p_ecef_m = ecef_from_llh(Llh{lat, lon, r.num(cl[2])});
    }
    check_position(t.path, r.line(), e.p_ecef_m);
    double s[3];
    Eigen::Matrix3d c_enu = Eigen::Matrix3d::Zero();
    bool enu = true;
    if (all_found(s_enu) && group(r, s_enu, s, "sigmas")) {
      c_enu.diagonal() << s[0] * s[0], s[1] * s[1], s[2] * s[2];
      e.has_cov = true;
    } else if (all_found(s_xyz) && group(r, s_xyz, s, "sigmas")) {
      e.cov_ecef_m2.diagonal() << s[0] * s[0], s[1] * s[1], s[2] * s[2];
      e.has_cov = true, enu = false;
    } else if (all_found(s_hu) && group(r, s_hu, s, "sigmas")) {
      c_enu.diagonal() << s[0] * s[0], s[0] * s[0], s[1] * s[1];
      e.has_cov = true;
    } else if (all_found(s_1) && group(r, s_1, s, "sigma")) {
      c_enu.diagonal().setConstant(s[0] * s[0]);
      e.has_cov = true;
    }
    if (e.has_cov) {
      if (enu) e.cov_ecef_m2 = cov_ecef_from_enu(c_enu, e.p_ecef_m);
      check_covariance(t.path, r.line(), e.cov_ecef_m2);
      e.std_enu_m = cov_enu_from_ecef(e.cov_ecef_m2, e.p_ecef_m).diagonal().cwiseSqrt();
      e.has_std = true;
    }
    if (cq >= 0) e.quality = static_cast<int>(r.integer(cq));
    double rpy[3];
    if (all_found(ca) && group(r, ca, rpy, "attitude")) {
      e.rpy_deg = Eigen::Vector3d(rpy[0], rpy[1], rpy[2]);
      e.has_attitude = true;
    }
    out.push_back(e);
  }
  return out;
}

}  // namespace plnav::io_detail
