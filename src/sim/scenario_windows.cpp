// The scenario's time windows along the drive: rover outages, a pseudolite's rover_blocked
// windows and the rover's sky mask (docs/simulate.md). One parser for the window part, so the
// three keys share their checks and messages.
#include <algorithm>

#include <fmt/format.h>

#include "plnav/core/constants.hpp"
#include "plnav/core/error.hpp"
#include "plnav/gnss/sky_sectors.hpp"
#include "scenario_detail.hpp"

namespace plnav::sim::detail {

using yaml::Reader;

namespace {

/// start_s and duration_s of one list entry (whose other keys the caller has checked).
DriveWindow parse_window(const Reader& r, const YAML::Node& o, const Scenario& s,
                         const std::string& where) {
  DriveWindow x;
  x.line = yaml::line_of(o);
  x.start_s = r.number(r.require(o, "start_s", where + "[]"), where + "[].start_s");
  x.duration_s = r.number(r.require(o, "duration_s", where + "[]"), where + "[].duration_s");
  if (!(x.duration_s > 0.0)) r.fail(o, where + "[].duration_s must be > 0");
  if (!(x.start_s >= 0.0) || x.start_s + x.duration_s > s.duration_s + 1e-9)
    r.fail(o, fmt::format("{} window {:.3f} .. {:.3f} s is outside the evaluated drive 0 .. "
                          "{:.3f} s (times are after the settling)",
                          where, x.start_s, x.start_s + x.duration_s, s.duration_s));
  return x;
}

/// Throws naming the later of two overlapping windows (w sorted by start).
void refuse_overlaps(const Reader& r, const std::vector<const DriveWindow*>& w,
                     const std::string& where) {
  for (size_t i = 1; i < w.size(); ++i)
    if (w[i]->start_s < w[i - 1]->start_s + w[i - 1]->duration_s)
      throw InputError(r.file(), std::max(w[i]->line, w[i - 1]->line),
                       fmt::format("{} windows starting at {:.3f} s and {:.3f} s overlap", where,
                                   w[i - 1]->start_s, w[i]->start_s));
}

}  // namespace

std::vector<DriveWindow> parse_drive_windows(const Reader& r, const YAML::Node& n,
                                             const Scenario& s, const std::string& where) {
  std::vector<DriveWindow> out;
  if (!n) return out;
  if (!n.IsSequence()) r.fail(n, where + " must be a list of {start_s, duration_s}");
  for (const auto& o : n) {
    r.check_keys(o, {"start_s", "duration_s"}, where + "[]");
    out.push_back(parse_window(r, o, s, where));
  }
  std::sort(out.begin(), out.end(),
            [](const DriveWindow& a, const DriveWindow& b) { return a.start_s < b.start_s; });
  std::vector<const DriveWindow*> ptr;
  for (const auto& w : out)
    ptr.push_back(&w);
  refuse_overlaps(r, ptr, where);
  return out;
}

std::vector<SkyMaskWindow> parse_sky_mask(const Reader& r, const YAML::Node& n, const Scenario& s) {
  const std::string where = "rover_sky_mask";
  std::vector<SkyMaskWindow> out;
  if (!n) return out;
  if (!n.IsSequence()) r.fail(n, where + " must be a list of {start_s, duration_s, sectors}");
  for (const auto& o : n) {
    r.check_keys(o, {"start_s", "duration_s", "sectors"}, where + "[]");
    SkyMaskWindow w;
    w.window = parse_window(r, o, s, where);
    w.sectors = parse_sky_sectors(r, r.require(o, "sectors", where + "[]"), where + "[].sectors");
    out.push_back(std::move(w));
  }
  std::sort(out.begin(), out.end(), [](const SkyMaskWindow& a, const SkyMaskWindow& b) {
    return a.window.start_s < b.window.start_s;
  });
  std::vector<const DriveWindow*> ptr;
  for (const auto& w : out)
    ptr.push_back(&w.window);
  refuse_overlaps(r, ptr, where);
  return out;
}

}  // namespace plnav::sim::detail
