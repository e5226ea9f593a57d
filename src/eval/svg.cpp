#include "plnav/eval/svg.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace plnav {

std::string xml_escape(const std::string& s) {
  std::string r;
  for (char c : s) {
    switch (c) {
      case '&':
        r += "&amp;";
        break;
      case '<':
        r += "&lt;";
        break;
      case '>':
        r += "&gt;";
        break;
      case '"':
        r += "&quot;";
        break;
      default:
        r += c;
    }
  }
  return r;
}

double nice_tick_step(double range, int target) {
  if (!(range > 0.0) || !std::isfinite(range)) return 1.0;
  const double raw = range / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (m * mag >= raw) return m * mag;
  return 10.0 * mag;
}

namespace {

struct Range {
  double lo, hi;
};

// Data range of one axis, with 5 % padding; fixed bounds win; a flat range gets +-1.
Range axis_range(const SvgPlot& p, bool x_axis) {
  double lo = INFINITY, hi = -INFINITY;
  for (const SvgSeries& s : p.series)
    for (const Eigen::Vector2d& v : s.xy) {
      const double a = x_axis ? v.x() : v.y();
      if (std::isfinite(a)) lo = std::min(lo, a), hi = std::max(hi, a);
    }
  if (!(lo <= hi)) lo = 0.0, hi = 1.0;
  if (hi - lo < 1e-9) lo -= 1.0, hi += 1.0;
  const double pad = 0.05 * (hi - lo);
  Range r{lo - pad, hi + pad};
  const double fmin = x_axis ? p.x_min : p.y_min, fmax = x_axis ? p.x_max : p.y_max;
  if (std::isfinite(fmin)) r.lo = fmin;
  if (std::isfinite(fmax)) r.hi = fmax;
  if (!(r.hi > r.lo)) r.hi = r.lo + 1.0;
  return r;
}

// Widens the range whose units per pixel are smaller so that both axes have the same scale.
void equalise(Range& x, Range& y, double w, double h) {
  const double sx = (x.hi - x.lo) / w, sy = (y.hi - y.lo) / h;
  if (sx > sy) {
    const double c = 0.5 * (y.lo + y.hi), half = 0.5 * sx * h;
    y = {c - half, c + half};
  } else {
    const double c = 0.5 * (x.lo + x.hi), half = 0.5 * sy * w;
    x = {c - half, c + half};
  }
}

std::string tick_label(double v, double step) {
  const int dec = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  if (std::abs(v) < step * 1e-6) v = 0.0;
  return fmt::format("{:.{}f}", v, dec);
}

}  // namespace

namespace {

// One plot as an <svg> element: the document itself (y_offset_px < 0) or a panel of a stack at
// y_offset_px inside the outer document; clip_id names its clip path (unique per document).
std::string render_svg_element(const SvgPlot& p, const std::string& clip_id, double y_offset_px) {
  const double W = p.width_px, H = p.height_px;
  const double L = SvgMargins::kLeft, T = SvgMargins::kTop;
  const double pw = W - L - SvgMargins::kRight, ph = H - T - SvgMargins::kBottom;
  Range xr = axis_range(p, true), yr = axis_range(p, false);
  if (p.equal_aspect) equalise(xr, yr, pw, ph);
  auto px = [&](double x) { return L + (x - xr.lo) / (xr.hi - xr.lo) * pw; };
  auto py = [&](double y) { return T + (yr.hi - y) / (yr.hi - yr.lo) * ph; };

  const std::string place = y_offset_px < 0 ? std::string("xmlns=\"http://www.w3.org/2000/svg\"")
                                            : fmt::format("x=\"0\" y=\"{:.0f}\"", y_offset_px);
  std::string s = fmt::format(
      "<svg {4} width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} "
      "{1}\" font-family=\"sans-serif\" font-size=\"12\">\n"
      "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      "<text class=\"title\" x=\"{2}\" y=\"22\" text-anchor=\"middle\" "
      "font-size=\"15\">{3}</text>\n",
      p.width_px, p.height_px, L + pw / 2, xml_escape(p.title), place);
  // Grid and ticks.
  const double xs = nice_tick_step(xr.hi - xr.lo), ys = nice_tick_step(yr.hi - yr.lo);
  for (double v = std::ceil(xr.lo / xs) * xs; v <= xr.hi + 1e-9 * xs; v += xs)
    s += fmt::format(
        "<line x1=\"{0:.2f}\" y1=\"{1:.2f}\" x2=\"{0:.2f}\" y2=\"{2:.2f}\" stroke=\"#ddd\"/>\n"
        "<text class=\"tick-x\" x=\"{0:.2f}\" y=\"{3:.2f}\" text-anchor=\"middle\">{4}</text>\n",
        px(v), T, T + ph, T + ph + 16, tick_label(v, xs));
  for (double v = std::ceil(yr.lo / ys) * ys; v <= yr.hi + 1e-9 * ys; v += ys)
    s += fmt::format(
        "<line x1=\"{0:.2f}\" y1=\"{1:.2f}\" x2=\"{2:.2f}\" y2=\"{1:.2f}\" stroke=\"#ddd\"/>\n"
        "<text class=\"tick-y\" x=\"{3:.2f}\" y=\"{4:.2f}\" text-anchor=\"end\">{5}</text>\n",
        L, py(v), L + pw, L - 6, py(v) + 4, tick_label(v, ys));
  s += fmt::format(
      "<rect class=\"frame\" x=\"{}\" y=\"{}\" width=\"{:.2f}\" height=\"{:.2f}\" fill=\"none\" "
      "stroke=\"black\"/>\n"
      "<text class=\"x-label\" x=\"{:.2f}\" y=\"{:.2f}\" text-anchor=\"middle\">{}</text>\n"
      "<text class=\"y-label\" x=\"16\" y=\"{:.2f}\" text-anchor=\"middle\" "
      "transform=\"rotate(-90 16 {:.2f})\">{}</text>\n",
      L, T, pw, ph, L + pw / 2, H - 12, xml_escape(p.x_label), T + ph / 2, T + ph / 2,
      xml_escape(p.y_label));
  // Series, clipped to the plot area.
  s += fmt::format(
      "<clipPath id=\"{0}\"><rect x=\"{1}\" y=\"{2}\" width=\"{3:.2f}\" height=\"{4:.2f}\"/>"
      "</clipPath>\n<g clip-path=\"url(#{0})\">\n",
      clip_id, L, T, pw, ph);
  for (const SvgSeries& ser : p.series) {
    const std::string label = xml_escape(ser.label);
    if (ser.markers) {
      for (const Eigen::Vector2d& v : ser.xy)
        if (v.allFinite())
          s += fmt::format(
              "<circle class=\"marker\" data-label=\"{}\" cx=\"{:.2f}\" cy=\"{:.2f}\" r=\"{:.1f}\" "
              "fill=\"{}\"/>\n",
              label, px(v.x()), py(v.y()), 1.5 * ser.width_px, ser.color);
      continue;
    }
    std::string pts;
    for (const Eigen::Vector2d& v : ser.xy)
      if (v.allFinite()) pts += fmt::format("{:.2f},{:.2f} ", px(v.x()), py(v.y()));
    if (!pts.empty()) pts.pop_back();
    s += fmt::format(
        "<polyline class=\"series\" data-label=\"{}\" fill=\"none\" stroke=\"{}\" "
        "stroke-width=\"{}\"{} points=\"{}\"/>\n",
        label, ser.color, ser.width_px, ser.dashed ? " stroke-dasharray=\"6,4\"" : "", pts);
  }
  s += "</g>\n";
  // Legend, top right inside the plot area.
  double ly = T + 16;
  for (const SvgSeries& ser : p.series) {
    const double lx = L + pw - 150;
    s += fmt::format(
        "<line x1=\"{:.2f}\" y1=\"{:.2f}\" x2=\"{:.2f}\" y2=\"{:.2f}\" stroke=\"{}\" "
        "stroke-width=\"3\"/>\n<text class=\"legend\" x=\"{:.2f}\" y=\"{:.2f}\">{}</text>\n",
        lx, ly - 4, lx + 24, ly - 4, ser.color, lx + 30, ly, xml_escape(ser.label));
    ly += 18;
  }
  s += "</svg>\n";
  return s;
}

}  // namespace

std::string render_svg(const SvgPlot& p) {
  return render_svg_element(p, "plotarea", -1.0);
}

std::string render_svg_stack(const std::vector<SvgPlot>& plots) {
  int w = 0, h = 0;
  for (const SvgPlot& p : plots)
    w = std::max(w, p.width_px), h += p.height_px;
  std::string s = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} "
      "{1}\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
      w, h);
  int y = 0;
  for (size_t i = 0; i < plots.size(); ++i) {
    s += render_svg_element(plots[i], fmt::format("plotarea{}", i), y);
    y += plots[i].height_px;
  }
  s += "</svg>\n";
  return s;
}

}  // namespace plnav
