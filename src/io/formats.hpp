#pragma once
/// @file formats.hpp
/// Private: parsers of every position/trajectory file kind into one common epoch record, and the
/// detection of the kind from the file's first lines. Public readers (positions.cpp,
/// trajectory.cpp) filter and convert these records.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "plnav/core/geodesy.hpp"
#include "plnav/core/gps_time.hpp"
#include "plnav/core/table.hpp"
#include "plnav/io/flagged_epochs.hpp"
#include "plnav/io/position_layout.hpp"

namespace plnav::io_detail {

/// kMapped: numbers in the columns of PositionLayout::columns (column_map.cpp).
enum class FileKind { kLsCsv, kTrajectoryCsv, kTruthCsv, kPlainCsv, kRtklibPos, kMapped };

/// Everything any supported file may say about one epoch.
struct FileEpoch {
  long line = 0;  ///< 1-based line of the record.
  GpsTime time;
  Eigen::Vector3d p_ecef_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d cov_ecef_m2 = Eigen::Matrix3d::Zero();
  Eigen::Vector3d v_ecef_m_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d rpy_deg = Eigen::Vector3d::Zero();
  Eigen::Vector3d ba_m_s2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d bg_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d std_enu_m = Eigen::Vector3d::Zero();
  double pdop = 0.0, hdop = 0.0, vdop = 0.0;
  int quality = 0;
  /// The chi2_flagged down-weight already applied to cov_ecef_m2 (1 = none); a sigma override
  /// replaces the covariance and must apply it again.
  double cov_scale = 1.0;
  /// Tight-coupling clock columns of a plnav trajectory CSV (clock_m, clock_drift_m_s,
  /// signals_used), if has_clock.
  double clock_m = 0.0, clock_drift_m_s = 0.0;
  int signals_used = 0;
  bool has_cov = false, has_velocity = false, has_attitude = false, has_bias = false,
       has_std = false, has_dop = false, has_clock = false;
};

struct ParseStats {
  long data_lines = 0;
  long skipped_status = 0;  ///< LS rows whose status is neither ok nor chi2_flagged.
  long skipped_pdop = 0;    ///< LS rows with a position whose PDOP is above max_pdop.
  FlaggedEpochCounts flagged;
  /// Time of the first LS row with a position, before the max_pdop and chi2_flagged skips
  /// (parse_ls_csv; other parsers skip no row with a position).
  std::optional<GpsTime> first_position_time;
};

/// Index of the first line that is neither blank nor a '#' comment; InputError when none.
size_t first_content_line(const TextLines& t);
/// Kind of a file from its first content line; InputError ("missing header", with the header
/// lines and layout options that would work, named as `names` says) when unknown.
FileKind detect_kind(const TextLines& t, const LayoutOptionNames& names = {});
/// Kind under a layout: kMapped for an explicit column map, or for an explicit frame and a
/// first content line that is not a recognised header; else detect_kind. A recognised header
/// must agree with an explicit frame and time scale (checked by parse_plain_csv).
FileKind detect_kind(const TextLines& t, const PositionLayout& layout);
/// The "missing header" message for content line index i.
std::string missing_header_message(const TextLines& t, size_t i, const LayoutOptionNames& names);

std::vector<FileEpoch> parse_rtklib_pos(const TextLines& t, ParseStats& st);
/// Rows whose status (lower-cased) is neither "ok" nor "chi2_flagged" are skipped and counted
/// (st.skipped_status); then, when max_pdop > 0, rows whose pdop is above it
/// (st.skipped_pdop); then chi2_flagged rows are used, skipped or down-weighted (covariance and
/// std scaled) by `flagged` and counted in st.flagged.
std::vector<FileEpoch> parse_ls_csv(const TextLines& t, ParseStats& st, FlaggedEpochs flagged,
                                    double max_pdop = 0.0);
std::vector<FileEpoch> parse_trajectory_csv(const TextLines& t, ParseStats& st);
/// local_origin: origin of e_m,n_m,u_m / n_m,e_m,d_m columns (required for them). An explicit
/// layout.frame / layout.time must agree with the header's columns.
std::vector<FileEpoch> parse_plain_csv(const TextLines& t, ParseStats& st,
                                       const std::optional<Llh>& local_origin = std::nullopt,
                                       const PositionLayout& layout = {});
/// The position columns a plain CSV header names (-1: absent) and the frame of the first
/// complete set (ECEF, LLH, ENU, NED in that order; kFromHeader: none).
struct PlainPositionColumns {
  int cx[3], cl[3], c_enu[3], c_ned[3];
  PositionFrame frame;
};
PlainPositionColumns plain_position_columns(const TableHeader& h);
/// A column-mapped table (layout.columns, or the default map for layout.frame).
std::vector<FileEpoch> parse_mapped_table(const TextLines& t, ParseStats& st,
                                          const PositionLayout& layout,
                                          const std::optional<Llh>& local_origin);
/// Adds layout.time_offset_s to every epoch (after the time-scale conversion).
void apply_time_offset(std::vector<FileEpoch>& ep, const PositionLayout& layout);

/// A local ENU frame: p_ecef = p_ecef_m + R_ecef_enu * p_enu.
struct LocalOrigin {
  Eigen::Vector3d p_ecef_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_ecef_enu = Eigen::Matrix3d::Identity();
};
/// The frame of a local origin; InputError at (path, line) naming names.origin when absent or
/// out of range. frame: "ENU" / "NED" for the message.
LocalOrigin local_origin(const std::string& path, long line, const std::optional<Llh>& origin,
                         const char* frame, const LayoutOptionNames& names);

/// Checks a covariance (m^2) is symmetric positive definite with every axis sigma within
/// limits::kMinPositionSigma_m..kMaxPositionSigma_m; InputError at the line otherwise.
void check_covariance(const std::string& path, long line, const Eigen::Matrix3d& c);
/// Checks an ECEF position lies within limits::kMinHeight_m..kMaxHeight_m of the ellipsoid;
/// InputError at the line otherwise (x = 0, y = -1e10, 2^32: unit, column or origin errors).
void check_position(const std::string& path, long line, const Eigen::Vector3d& p_ecef_m);

}  // namespace plnav::io_detail
