// SVG heat maps with a viridis colour bar (no plotting library).
#include "plnav/plan/maps.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "plnav/eval/svg.hpp"

namespace plnav::plan {
namespace {

constexpr int kWidth = 860, kHeight = 680;
constexpr int kLeft = 75, kRight = 170, kTop = 45, kBottom = 55;
/// Marker labels: font size (px) and the width (px) allowed per character, 0.6 em: wider than
/// the average glyph of a proportional sans-serif font, so the estimate errs on the safe side.
constexpr int kLabelFont_px = 12;
constexpr double kLabelCharWidth_px = 0.6 * kLabelFont_px;

struct Frame {
  double e0, n0, scale;  ///< Data (m) at the plot's lower-left and px per m.
  int x0, y0, w, h;      ///< Plot area in px.
  double px(double e) const { return x0 + (e - e0) * scale; }
  double py(double n) const { return y0 + h - (n - n0) * scale; }
};

Frame frame_of(const MapSpec& s) {
  Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
  for (const auto& p : s.points_en_m)
    lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  for (const auto& m : s.markers)
    lo = lo.cwiseMin(m.en_m), hi = hi.cwiseMax(m.en_m);
  if (!(lo.x() <= hi.x())) lo = hi = Eigen::Vector2d::Zero();
  const double pad = std::max({(hi - lo).maxCoeff() * 0.05, s.cell_m, 1.0});
  lo.array() -= pad;
  hi.array() += pad;
  Frame f;
  f.w = kWidth - kLeft - kRight;
  f.h = kHeight - kTop - kBottom;
  f.scale = std::min(f.w / (hi.x() - lo.x()), f.h / (hi.y() - lo.y()));  // equal aspect
  f.e0 = lo.x() - (f.w / f.scale - (hi.x() - lo.x())) / 2;
  f.n0 = lo.y() - (f.h / f.scale - (hi.y() - lo.y())) / 2;
  f.x0 = kLeft;
  f.y0 = kTop;
  return f;
}

double colour_position(const MapSpec& s, double v) {
  if (s.log_scale) return std::log(v / s.v_min) / std::log(s.v_max / s.v_min);
  return (v - s.v_min) / (s.v_max - s.v_min);
}

void axes(std::string& o, const Frame& f) {
  o += fmt::format(R"(<rect x="{}" y="{}" width="{}" height="{}" fill="none" stroke="#333"/>)",
                   f.x0, f.y0, f.w, f.h);
  o += "\n";
  const double se = nice_tick_step(f.w / f.scale), sn = nice_tick_step(f.h / f.scale);
  for (double e = std::ceil(f.e0 / se) * se; e <= f.e0 + f.w / f.scale; e += se)
    o += fmt::format(R"(<text class="tick-x" x="{:.1f}" y="{}" text-anchor="middle" )"
                     R"(font-size="12">{:g}</text>)"
                     "\n",
                     f.px(e), f.y0 + f.h + 18, e);
  for (double n = std::ceil(f.n0 / sn) * sn; n <= f.n0 + f.h / f.scale; n += sn)
    o += fmt::format(R"(<text class="tick-y" x="{}" y="{:.1f}" text-anchor="end" )"
                     R"(font-size="12">{:g}</text>)"
                     "\n",
                     f.x0 - 6, f.py(n) + 4, n);
  o += fmt::format(R"~(<text x="{}" y="{}" text-anchor="middle" font-size="13">east (m)</text>)~",
                   f.x0 + f.w / 2, kHeight - 15);
  o += fmt::format(R"(<text x="18" y="{}" text-anchor="middle" font-size="13" )"
                   R"~(transform="rotate(-90 18 {})">north (m)</text>)~"
                   "\n",
                   f.y0 + f.h / 2, f.y0 + f.h / 2);
}

/// Tick values of the colour bar.
std::vector<double> bar_ticks(const MapSpec& s) {
  std::vector<double> t;
  if (s.log_scale) {
    for (double dec = std::pow(10.0, std::floor(std::log10(s.v_min))); dec <= s.v_max; dec *= 10)
      for (double m : {1.0, 2.0, 5.0})
        if (m * dec >= s.v_min * (1 - 1e-9) && m * dec <= s.v_max * (1 + 1e-9))
          t.push_back(m * dec);
  } else {
    const double st = nice_tick_step(s.v_max - s.v_min, 5);
    for (double v = std::ceil(s.v_min / st) * st; v <= s.v_max + 1e-9 * st; v += st)
      t.push_back(v);
  }
  return t;
}

void colour_bar(std::string& o, const MapSpec& s) {
  const int x = kWidth - kRight + 30, y = kTop, w = 22, h = kHeight - kTop - kBottom;
  const int steps = 64;
  for (int i = 0; i < steps; ++i) {
    const double t0 = double(i) / steps;
    o += fmt::format(R"(<rect x="{}" y="{:.2f}" width="{}" height="{:.2f}" fill="{}"/>)", x,
                     y + h * (1.0 - t0 - 1.0 / steps), w, h / double(steps) + 0.5,
                     viridis_hex(t0 + 0.5 / steps));
  }
  o += fmt::format(R"(<rect class="colour-bar" x="{}" y="{}" width="{}" height="{}" )"
                   R"(fill="none" stroke="#333"/>)"
                   "\n",
                   x, y, w, h);
  for (double v : bar_ticks(s)) {
    const double yy = y + h * (1.0 - std::clamp(colour_position(s, v), 0.0, 1.0));
    o += fmt::format(R"(<line x1="{}" y1="{:.1f}" x2="{}" y2="{:.1f}" stroke="#333"/>)"
                     R"(<text class="tick-bar" x="{}" y="{:.1f}" font-size="12">{:g}</text>)"
                     "\n",
                     x + w, yy, x + w + 4, yy, x + w + 7, yy + 4, v);
  }
  const int cx = x + w + 55, cy = y + h / 2;
  o += fmt::format(R"(<text class="bar-label" x="{}" y="{}" text-anchor="middle" font-size="13" )"
                   R"~(transform="rotate(-90 {} {})">{}</text>)~"
                   "\n",
                   cx, cy, cx, cy, xml_escape(s.bar_label));
}

void marker(std::string& o, const Frame& f, const MapMarker& m) {
  const double x = f.px(m.en_m.x()), y = f.py(m.en_m.y());
  switch (m.kind) {
    case MapMarker::Kind::kCandidate:
      o += fmt::format(R"(<circle class="candidate" cx="{:.1f}" cy="{:.1f}" r="3" fill="#ffffff" )"
                       R"(stroke="#222222" stroke-width="1"/>)",
                       x, y);
      return;
    case MapMarker::Kind::kBase:
      o += fmt::format(R"(<rect class="base" x="{:.1f}" y="{:.1f}" width="10" height="10" )"
                       R"(fill="#ffffff" stroke="#000"/>)",
                       x - 5, y - 5);
      break;
    case MapMarker::Kind::kFixed:
    case MapMarker::Kind::kChosen: {
      const bool chosen = m.kind == MapMarker::Kind::kChosen;
      o += fmt::format(R"(<path class="{}" d="M {:.1f} {:.1f} l 7 12 l -14 0 z" fill="{}" )"
                       R"(stroke="#000" stroke-width="1.2"/>)",
                       chosen ? "pl-chosen" : "pl-fixed", x, y - 8, chosen ? "#e8112d" : "#ffffff");
      break;
    }
  }
  // The label stays inside the plot area: right of the marker, or left of it (anchored at its
  // end) when it would run past the right edge into the colour bar; below the marker when it
  // would run above the top edge.
  const double width = kLabelCharWidth_px * static_cast<double>(m.label.size());
  const bool left = x + 9 + width > f.x0 + f.w;
  const double ty = y - 6 - kLabelFont_px < f.y0 ? y + 6 + kLabelFont_px : y - 6;
  o += fmt::format(R"(<text class="marker-label" x="{:.1f}" y="{:.1f}" font-size="{}" )"
                   R"(text-anchor="{}" stroke="#fff" stroke-width="3" paint-order="stroke">{})"
                   R"(</text>)"
                   "\n",
                   left ? x - 9 : x + 9, ty, kLabelFont_px, left ? "end" : "start",
                   xml_escape(m.label));
}

}  // namespace

std::array<double, 3> viridis(double t) {
  // Degree-6 least-squares polynomial fit of matplotlib's viridis table, per channel,
  // coefficients c0..c6 (published with the "viridis polynomial" approximations).
  static constexpr double c[7][3] = {{0.2777273272234177, 0.005407344544966578, 0.3340998053353061},
                                     {0.1050930431085774, 1.404613529898575, 1.384590162594685},
                                     {-0.3308618287255563, 0.214847559468213, 0.09509516302823659},
                                     {-4.634230498983486, -5.799100973351585, -19.33244095627987},
                                     {6.228269936347081, 14.17993336680509, 56.69055260068105},
                                     {4.776384997670288, -13.74514537774601, -65.35303263337234},
                                     {-5.435455855934631, 4.645852612178535, 26.3124352495832}};
  t = std::clamp(t, 0.0, 1.0);
  std::array<double, 3> rgb{};
  for (int ch = 0; ch < 3; ++ch) {
    double v = c[6][ch];
    for (int i = 5; i >= 0; --i)
      v = v * t + c[i][ch];
    rgb[size_t(ch)] = std::clamp(v, 0.0, 1.0);
  }
  return rgb;
}

std::string viridis_hex(double t) {
  const auto c = viridis(t);
  const auto b = [](double v) { return static_cast<int>(std::lround(v * 255.0)); };
  return fmt::format("#{:02x}{:02x}{:02x}", b(c[0]), b(c[1]), b(c[2]));
}

std::string render_map(const MapSpec& s) {
  const Frame f = frame_of(s);
  std::string o = fmt::format(
      R"(<svg xmlns="http://www.w3.org/2000/svg" width="{}" height="{}" viewBox="0 0 {} {}">)"
      "\n"
      R"(<rect width="100%" height="100%" fill="#ffffff"/>)"
      "\n"
      R"(<text class="title" x="{}" y="26" text-anchor="middle" font-size="15">{}</text>)"
      "\n",
      kWidth, kHeight, kWidth, kHeight, kLeft + f.w / 2, xml_escape(s.title));
  for (size_t i = 0; i < s.points_en_m.size(); ++i) {
    const double v = i < s.values.size() ? s.values[i] : std::nan("");
    const std::string fill =
        std::isfinite(v) ? viridis_hex(colour_position(s, v)) : std::string("#bbbbbb");
    const double x = f.px(s.points_en_m[i].x()), y = f.py(s.points_en_m[i].y());
    if (s.cell_m > 0.0) {
      const double c = s.cell_m * f.scale;
      o += fmt::format(R"(<rect class="cell" x="{:.2f}" y="{:.2f}" width="{:.2f}" height="{:.2f}" )"
                       R"(fill="{}" data-value="{:.6g}"/>)"
                       "\n",
                       x - c / 2, y - c / 2, c + 0.3, c + 0.3, fill, v);
    } else {
      o += fmt::format(R"(<circle class="cell" cx="{:.2f}" cy="{:.2f}" r="4" fill="{}" )"
                       R"(data-value="{:.6g}"/>)"
                       "\n",
                       x, y, fill, v);
    }
  }
  axes(o, f);
  for (const auto& m : s.markers)
    marker(o, f, m);
  colour_bar(o, s);
  o += "</svg>\n";
  return o;
}

}  // namespace plnav::plan
