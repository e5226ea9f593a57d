#include "plnav/eval/plots.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "plnav/core/geodesy.hpp"

namespace plnav {

const std::string& series_color(size_t i) {
  static const std::vector<std::string> c = {"#1f77b4", "#d62728", "#2ca02c",
                                             "#ff7f0e", "#9467bd", "#8c564b"};
  return c[i % c.size()];
}

namespace {

// Start of the shown window: window_s before the latest time of any series, or none.
template <typename Times>
std::optional<GpsTime> window_start(const Times& latest_times, double window_s) {
  if (window_s <= 0.0 || latest_times.empty()) return std::nullopt;
  GpsTime end = latest_times.front();
  for (const GpsTime& t : latest_times)
    end = std::max(end, t);
  return end - window_s;
}

SvgPlot base(const std::string& title, const std::string& xl, const std::string& yl,
             const PlotOptions& opt) {
  SvgPlot p;
  p.title = title, p.x_label = xl, p.y_label = yl;
  p.width_px = opt.width_px, p.height_px = opt.height_px;
  return p;
}

}  // namespace

SvgPlot enu_trajectory_plot(const std::vector<TrajectoryPoint>& truth,
                            const std::vector<NamedTrajectory>& estimates,
                            const Eigen::Vector3d& origin_ecef_m, const PlotOptions& opt) {
  std::vector<GpsTime> ends;
  if (!truth.empty()) ends.push_back(truth.back().time);
  for (const auto& e : estimates)
    if (!e.points.empty()) ends.push_back(e.points.back().time);
  const std::optional<GpsTime> from = window_start(ends, opt.window_s);
  const EnuFrame frame(origin_ecef_m);
  auto to_series = [&](const std::vector<TrajectoryPoint>& pts, const std::string& label,
                       const std::string& color) {
    SvgSeries s;
    s.label = label, s.color = color;
    for (const TrajectoryPoint& p : pts)
      if (!from || p.time >= *from) s.xy.push_back(frame.enu_from_ecef(p.p_ecef_m).head<2>());
    return s;
  };
  SvgPlot p = base(opt.window_s > 0 ? fmt::format("ENU trajectory (last {:g} s)", opt.window_s)
                                    : "ENU trajectory",
                   "east (m)", "north (m)", opt);
  p.equal_aspect = true;
  if (!truth.empty()) {
    p.series.push_back(to_series(truth, "truth", "#000000"));
    p.series.back().dashed = true;
  }
  for (size_t i = 0; i < estimates.size(); ++i)
    p.series.push_back(to_series(estimates[i].points, estimates[i].name, series_color(i)));
  return p;
}

SvgPlot error_time_plot(const std::vector<ErrorSeries>& series, const GpsTime& t0, bool horizontal,
                        const PlotOptions& opt) {
  std::vector<GpsTime> ends;
  for (const auto& s : series)
    if (!s.epochs.empty()) ends.push_back(s.epochs.back().time);
  const std::optional<GpsTime> from = window_start(ends, opt.window_s);
  SvgPlot p = base(horizontal ? "2D error" : "3D error", "time (s)",
                   horizontal ? "2D error (m)" : "3D error (m)", opt);
  p.y_min = 0.0;
  for (size_t i = 0; i < series.size(); ++i) {
    SvgSeries s;
    s.label = series[i].name, s.color = series_color(i);
    for (const EpochError& e : series[i].epochs)
      if (!from || e.time >= *from)
        s.xy.emplace_back(e.time - t0, horizontal ? e.err_2d_m : e.err_3d_m);
    p.series.push_back(s);
  }
  return p;
}

SvgPlot dop_time_plot(const ErrorSeries& series, const GpsTime& t0, const PlotOptions& opt) {
  std::vector<GpsTime> ends;
  if (!series.epochs.empty()) ends.push_back(series.epochs.back().time);
  const std::optional<GpsTime> from = window_start(ends, opt.window_s);
  SvgPlot p = base("DOP " + series.name, "time (s)", "DOP", opt);
  p.y_min = 0.0;
  const char* names[3] = {"PDOP", "HDOP", "VDOP"};
  for (int k = 0; k < 3; ++k) {
    SvgSeries s;
    s.label = names[k], s.color = series_color(static_cast<size_t>(k));
    for (const EpochError& e : series.epochs)
      if (e.has_dop && (!from || e.time >= *from))
        s.xy.emplace_back(e.time - t0, k == 0 ? e.pdop : k == 1 ? e.hdop : e.vdop);
    p.series.push_back(s);
  }
  return p;
}

std::vector<SvgPlot> clock_time_plots(const NamedTrajectory& series, const GpsTime& t0,
                                      const PlotOptions& opt) {
  std::vector<GpsTime> ends;
  for (const TrajectoryPoint& p : series.points)
    if (p.has_clock) ends.assign(1, p.time);
  if (ends.empty()) return {};
  const std::optional<GpsTime> from = window_start(ends, opt.window_s);
  PlotOptions half = opt;
  half.height_px = std::max(200, opt.height_px / 2);
  SvgPlot drift =
      base("receiver clock drift " + series.name, "time (s)", "clock drift (m/s)", half);
  SvgPlot clock = base("receiver clock " + series.name, "time (s)", "clock (m)", half);
  SvgSeries d, c;
  d.label = "clock_drift_m_s", c.label = "clock_m";
  d.color = c.color = series_color(0);
  for (const TrajectoryPoint& p : series.points)
    if (p.has_clock && (!from || p.time >= *from)) {
      d.xy.emplace_back(p.time - t0, p.clock_drift_m_s);
      c.xy.emplace_back(p.time - t0, p.clock_m);
    }
  drift.series.push_back(d);
  clock.series.push_back(c);
  return {drift, clock};
}

std::string render_kml(const std::string& name, const std::vector<NamedTrajectory>& series) {
  // KML colours are aabbggrr.
  auto kml_color = [](const std::string& rgb) {
    return fmt::format("ff{}{}{}", rgb.substr(5, 2), rgb.substr(3, 2), rgb.substr(1, 2));
  };
  std::string s = fmt::format(
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<kml xmlns=\"http://www.opengis.net/kml/2.2\">\n<Document>\n<name>{}</name>\n",
      xml_escape(name));
  for (size_t i = 0; i < series.size(); ++i) {
    const auto& pts = series[i].points;
    if (pts.empty()) continue;
    const std::string nm = xml_escape(series[i].name);
    const std::string color = series[i].name == "truth" ? "ff000000" : kml_color(series_color(i));
    std::string coords;
    for (const TrajectoryPoint& p : pts) {
      const Llh l = llh_from_ecef(p.p_ecef_m);
      coords += fmt::format("{:.9f},{:.9f},0 ", l.lon_deg, l.lat_deg);
    }
    coords.pop_back();
    const Llh first = llh_from_ecef(pts.front().p_ecef_m);
    s += fmt::format(
        "<Placemark>\n<name>{0}</name>\n<Style><LineStyle><color>{1}</color><width>2</width>"
        "</LineStyle></Style>\n<LineString>\n<tessellate>1</tessellate>\n"
        "<altitudeMode>clampToGround</altitudeMode>\n<coordinates>{2}</coordinates>\n"
        "</LineString>\n</Placemark>\n"
        "<Placemark>\n<name>{0} start {3}</name>\n<Point><coordinates>{4:.9f},{5:.9f},0"
        "</coordinates></Point>\n</Placemark>\n",
        nm, color, coords, pts.front().time.to_string(1), first.lon_deg, first.lat_deg);
  }
  s += "</Document>\n</kml>\n";
  return s;
}

}  // namespace plnav
