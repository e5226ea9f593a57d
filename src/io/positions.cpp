#include "plnav/io/positions.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "formats.hpp"
#include "plnav/core/error.hpp"
#include "plnav/core/geodesy.hpp"

namespace plnav {

using io_detail::FileEpoch;
using io_detail::FileKind;

Eigen::Matrix3d rtklib_sd_to_cov_enu(double sdn, double sde, double sdu, double sdne, double sdeu,
                                     double sdun) {
  // Inverse of RTKLIB's sqvar(): c = sign(s) * s^2.
  auto var = [](double s) { return s < 0.0 ? -s * s : s * s; };
  Eigen::Matrix3d c;
  c << sde * sde, var(sdne), var(sdeu),  //
      var(sdne), sdn * sdn, var(sdun),   //
      var(sdeu), var(sdun), sdu * sdu;
  return c;
}

double gps_minus_utc_s(const GpsTime& utc_reading) {
  // Dates (UTC) from which GPS - UTC took the next whole second, starting at 1 s in 1981.
  static const CalendarTime kSteps[] = {
      {1981, 7, 1, 0, 0, 0}, {1982, 7, 1, 0, 0, 0}, {1983, 7, 1, 0, 0, 0}, {1985, 7, 1, 0, 0, 0},
      {1988, 1, 1, 0, 0, 0}, {1990, 1, 1, 0, 0, 0}, {1991, 1, 1, 0, 0, 0}, {1992, 7, 1, 0, 0, 0},
      {1993, 7, 1, 0, 0, 0}, {1994, 7, 1, 0, 0, 0}, {1996, 1, 1, 0, 0, 0}, {1997, 7, 1, 0, 0, 0},
      {1999, 1, 1, 0, 0, 0}, {2006, 1, 1, 0, 0, 0}, {2009, 1, 1, 0, 0, 0}, {2012, 7, 1, 0, 0, 0},
      {2015, 7, 1, 0, 0, 0}, {2017, 1, 1, 0, 0, 0}};
  double n = 0.0;
  for (const CalendarTime& c : kSteps)
    if (!(utc_reading < GpsTime::from_calendar(c))) n += 1.0;
  return n;
}

Eigen::Matrix3d cov_ecef_from_enu(const Eigen::Matrix3d& cov_enu_m2,
                                  const Eigen::Vector3d& at_ecef_m) {
  const Eigen::Matrix3d r = rot_enu_from_ecef(llh_from_ecef(at_ecef_m));
  return r.transpose() * cov_enu_m2 * r;
}

Eigen::Matrix3d cov_enu_from_ecef(const Eigen::Matrix3d& cov_ecef_m2,
                                  const Eigen::Vector3d& at_ecef_m) {
  const Eigen::Matrix3d r = rot_enu_from_ecef(llh_from_ecef(at_ecef_m));
  return r * cov_ecef_m2 * r.transpose();
}

namespace {

PositionFormat format_of(FileKind k) {
  switch (k) {
    case FileKind::kLsCsv:
      return PositionFormat::kPlnavLs;
    case FileKind::kRtklibPos:
      return PositionFormat::kRtklibPos;
    case FileKind::kMapped:
      return PositionFormat::kColumnMap;
    default:
      return PositionFormat::kPlainCsv;
  }
}

bool contains(const std::vector<int>& v, int x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

}  // namespace

std::vector<PositionMeasurement> read_positions(const std::string& path,
                                                const PositionReadOptions& opt,
                                                PositionReadReport* report) {
  if (opt.sigma_scale <= 0.0 || !std::isfinite(opt.sigma_scale))
    throw InputError(fmt::format("sigma scale must be > 0 (got {})", opt.sigma_scale));
  if ((opt.sigma_override_h_m > 0.0) != (opt.sigma_override_u_m > 0.0) ||
      opt.sigma_override_h_m < 0.0 || opt.sigma_override_u_m < 0.0)
    throw InputError("sigma override: give both horizontal and vertical sigma > 0, or neither");
  if (!(opt.max_pdop >= 0.0) || !std::isfinite(opt.max_pdop))
    throw InputError(path, 0,
                     fmt::format("max PDOP must be >= 0 (0: no limit; got {})", opt.max_pdop));
  const TextLines t = read_lines(path);
  validate_layout(opt.layout);
  FileKind kind = io_detail::detect_kind(t, opt.layout);
  switch (opt.format) {  // an explicit format must agree with the content
    case PositionFormat::kAuto:
    case PositionFormat::kColumnMap:
      break;
    case PositionFormat::kPlnavLs:
    case PositionFormat::kRtklibPos:
      if (format_of(kind) != opt.format)
        throw InputError(path, 0, "file content does not match the requested position format");
      break;
    case PositionFormat::kPlainCsv:
      if (kind == FileKind::kRtklibPos || kind == FileKind::kLsCsv)
        throw InputError(path, 0, "file content does not match the requested position format");
      if (kind != FileKind::kMapped) kind = FileKind::kPlainCsv;
      break;
  }
  if (opt.max_pdop > 0.0 && kind != FileKind::kLsCsv)
    throw InputError(path, 0, "a PDOP limit needs a plnav ls CSV (this file has no pdop column)");
  io_detail::ParseStats st;
  std::vector<FileEpoch> ep;
  switch (kind) {
    case FileKind::kLsCsv:
      ep = io_detail::parse_ls_csv(t, st, opt.chi2_flagged, opt.max_pdop);
      break;
    case FileKind::kRtklibPos:
      ep = io_detail::parse_rtklib_pos(t, st);
      break;
    case FileKind::kTrajectoryCsv:
      ep = io_detail::parse_trajectory_csv(t, st);
      break;
    case FileKind::kTruthCsv:
      throw InputError(path, 0, "a truth.csv is not a position-measurement file");
    case FileKind::kPlainCsv:
      ep = io_detail::parse_plain_csv(t, st, opt.local_origin, opt.layout);
      break;
    case FileKind::kMapped:
      ep = io_detail::parse_mapped_table(t, st, opt.layout, opt.local_origin);
      break;
  }
  if (st.data_lines == 0) throw InputError(path, 0, "no data lines");
  PositionReadReport rep;
  // Before the quality filter below (and, for an LS CSV, before its PDOP and chi2 skips).
  if (st.first_position_time)
    rep.first_position_time = *st.first_position_time + opt.layout.time_offset_s;
  else if (!ep.empty())
    rep.first_position_time = ep.front().time + opt.layout.time_offset_s;
  io_detail::apply_time_offset(ep, opt.layout);
  rep.format = format_of(kind);
  rep.data_lines = st.data_lines;
  rep.skipped_status = st.skipped_status;
  rep.skipped_pdop = st.skipped_pdop;
  rep.flagged = st.flagged;
  std::vector<PositionMeasurement> out;
  out.reserve(ep.size());
  for (const FileEpoch& e : ep) {
    if ((!opt.keep_quality.empty() && !contains(opt.keep_quality, e.quality)) ||
        contains(opt.skip_quality, e.quality)) {
      ++rep.skipped_quality;
      continue;
    }
    PositionMeasurement m{e.time,    e.p_ecef_m,     e.cov_ecef_m2, e.quality,
                          e.has_cov, e.has_velocity, e.v_ecef_m_s};
    if (opt.sigma_override_h_m > 0.0) {
      const double sh2 = opt.sigma_override_h_m * opt.sigma_override_h_m;
      const Eigen::Vector3d d(sh2, sh2, opt.sigma_override_u_m * opt.sigma_override_u_m);
      // The chi2_flagged down-weight holds for the overriding sigmas too.
      m.cov_ecef_m2 = e.cov_scale * cov_ecef_from_enu(d.asDiagonal(), m.p_ecef_m);
      m.has_cov = true;
    } else if (m.has_cov) {
      m.cov_ecef_m2 *= opt.sigma_scale * opt.sigma_scale;
    }
    out.push_back(m);
  }
  rep.kept = static_cast<long>(out.size());
  if (report) *report = rep;
  return out;
}

}  // namespace plnav
