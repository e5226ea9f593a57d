#include "plnav/gnss/base_position.hpp"

#include <algorithm>
#include <array>
#include <fstream>

#include <fmt/format.h>

#include "plnav/core/error.hpp"
#include "plnav/core/geodesy.hpp"
#include "plnav/core/limits.hpp"
#include "plnav/core/median.hpp"

namespace plnav {

void check_base_position(const Eigen::Vector3d& given_ecef_m, const RinexObsHeader& header,
                         const std::string& base_file, const BasePositionSource& source) {
  if (!header.has_approx_position || header.approx_position_ecef_m.isZero()) return;
  const Eigen::Vector3d& hdr = header.approx_position_ecef_m;
  const double d_m = (given_ecef_m - hdr).norm();
  if (d_m <= limits::kMaxBaseHeaderOffset_m) return;
  const Llh g = llh_from_ecef(given_ecef_m), h = llh_from_ecef(hdr);
  const std::string msg = fmt::format(
      "{}: the base position ({:.7f} deg, {:.7f} deg, {:.1f} m) is {:.1f} km from the APPROX "
      "POSITION XYZ of {} ({:.7f} deg, {:.7f} deg, {:.1f} m); more than {:g} km apart is a "
      "wrong station or a sign slip (docs/limits.md), and every solution would be shifted by "
      "it. Correct the position, or the header if it is the header that is wrong",
      source.what, g.lat_deg, g.lon_deg, g.h_m, d_m / 1e3, base_file, h.lat_deg, h.lon_deg, h.h_m,
      limits::kMaxBaseHeaderOffset_m / 1e3);
  if (source.file.empty()) throw InputError(msg);
  throw InputError(source.file, source.line, msg);
}

namespace {

/// Epochs of the base file that the SPP solves (evenly spread: a bad stretch does not decide).
constexpr size_t kBaseSppEpochs = 20;
/// Usable SPP epochs needed for a comparison; fewer leave the base unchecked.
constexpr int kMinBaseSppEpochs = 3;
/// Epochs with a larger PDOP are not used: their SPP can be tens of metres off.
constexpr double kMaxBaseSppPdop = 10.0;

}  // namespace

BaseSpp base_spp(const RinexObs& base, const LsInputs& in, const LsRunOptions& run_options) {
  BaseSpp out;
  if (base.epochs.empty() || !in.ephemeris) return out;
  RinexObs sample;
  sample.path = base.path;
  sample.header = base.header;
  // Started from the Earth centre: the header's position is what this checks.
  sample.header.has_approx_position = false;
  sample.header.approx_position_ecef_m.setZero();
  const size_t n = base.epochs.size();
  const size_t m = std::min(n, kBaseSppEpochs);
  for (size_t k = 0; k < m; ++k)
    sample.epochs.push_back(base.epochs[m == 1 ? 0 : k * (n - 1) / (m - 1)]);
  LsRunOptions o;
  o.codes = run_options.codes;
  o.models = run_options.models;
  o.klobuchar_override = run_options.klobuchar_override;
  o.estimate_system_bias = run_options.estimate_system_bias;
  o.selection.systems = run_options.selection.systems;
  o.selection.elev_mask_rad = run_options.selection.elev_mask_rad;
  o.selection.max_gps = 0;
  o.selection.all_pls = false;
  o.ls.chi2_mode = Chi2Mode::kOff;
  LsInputs spp;
  spp.rover = &sample;
  spp.ephemeris = in.ephemeris;
  spp.klobuchar = in.klobuchar;
  const LsRun run = run_least_squares(spp, o);
  std::array<std::vector<double>, 3> xyz;
  for (const LsEpochResult& e : run.epochs) {
    ++out.epochs_tried;
    if (!has_position(e.status) || !(e.solution.dop.pdop <= kMaxBaseSppPdop)) continue;
    for (int i = 0; i < 3; ++i)
      xyz[i].push_back(e.solution.p_ecef_m[i]);
    ++out.epochs_used;
  }
  if (out.epochs_used < kMinBaseSppEpochs) return out;
  for (int i = 0; i < 3; ++i)
    out.p_ecef_m[i] = mean_of_two_median(std::move(xyz[i]));  // per axis over the SPP epochs
  out.valid = true;
  return out;
}

std::string base_spp_note(const std::string& who, const Eigen::Vector3d& base_ecef_m,
                          const BaseSpp& spp) {
  if (!spp.valid)
    return fmt::format(
        "{}: base position not checked against an SPP of the base's observations: {} of {} "
        "epochs solved with PDOP <= {:g} (needs {})\n",
        who, spp.epochs_used, spp.epochs_tried, kMaxBaseSppPdop, kMinBaseSppEpochs);
  return fmt::format(
      "{}: base position {:.1f} m from an SPP of the base's observations (median of {} epochs; "
      "limit {:g} m)\n",
      who, (base_ecef_m - spp.p_ecef_m).norm(), spp.epochs_used, limits::kMaxBaseSppOffset_m);
}

long rinex_header_line(const std::string& base_file, const std::string& label) {
  std::ifstream in(base_file);
  std::string line;
  for (long k = 1; std::getline(in, line); ++k) {
    if (line.find(label) != std::string::npos) return k;
    if (line.find("END OF HEADER") != std::string::npos) break;
  }
  return 0;
}

BaseSpp check_base_against_spp(const Eigen::Vector3d& base_ecef_m, const RinexObs& base,
                               const LsInputs& in, const LsRunOptions& run_options,
                               const BasePositionSource& source) {
  const BaseSpp spp = base_spp(base, in, run_options);
  if (!spp.valid) return spp;
  const double d_m = (base_ecef_m - spp.p_ecef_m).norm();
  if (d_m <= limits::kMaxBaseSppOffset_m) return spp;
  const Llh g = llh_from_ecef(base_ecef_m), s = llh_from_ecef(spp.p_ecef_m);
  const std::string msg = fmt::format(
      "{}: the base position ({:.7f} deg, {:.7f} deg, {:.1f} m) is {:.1f} m from a single-point "
      "solution (SPP) of the base's own observations in {} ({:.7f} deg, {:.7f} deg, {:.1f} m; "
      "median of {} epochs); more than {:g} m apart is a wrong point (another station, a typo, "
      "a wrong header: docs/limits.md), and every solution would be shifted by it. Correct the "
      "position (for a wrong header: give the base position)",
      source.what, g.lat_deg, g.lon_deg, g.h_m, d_m,
      base.path.empty() ? "the base file" : base.path, s.lat_deg, s.lon_deg, s.h_m, spp.epochs_used,
      limits::kMaxBaseSppOffset_m);
  if (source.file.empty()) throw InputError(msg);
  throw InputError(source.file, source.line, msg);
}

}  // namespace plnav
