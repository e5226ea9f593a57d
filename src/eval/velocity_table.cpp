// The velocity error table of an experiment (results.hpp, docs/evaluate.md "Velocity error").
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "plnav/eval/results.hpp"

namespace plnav {

namespace {

std::string velocity_cell(double mean, double sd, bool with_std, const char* pm) {
  if (!std::isfinite(mean)) return "-";
  if (!with_std) return fmt::format("{:.3f}", mean);
  return fmt::format("{:.3f} {} {:.3f}", mean, pm, sd);
}

// Header row, then one row per algorithm with velocity epochs.
std::vector<std::vector<std::string>> velocity_rows(const ExperimentResults& r, const char* pm) {
  const bool s = r.seeds() > 1;
  std::vector<std::vector<std::string>> rows;
  rows.push_back({"signals", "alg", "epochs", "2D RMS", "2D max", "3D RMS"});
  for (const ConfigurationResult& c : r.configurations)
    for (const AlgResult& a : c.algs) {
      const AggregatedMetrics g = aggregate(a.per_seed);
      if (g.mean.v_epochs <= 0 || !std::isfinite(g.mean.v_rmse_2d_m_s)) continue;
      rows.push_back({c.name, algorithm_label(a.alg), std::to_string(g.mean.v_epochs),
                      velocity_cell(g.mean.v_rmse_2d_m_s, g.std.v_rmse_2d_m_s, s, pm),
                      velocity_cell(g.mean.v_max_2d_m_s, g.std.v_max_2d_m_s, s, pm),
                      velocity_cell(g.mean.v_rmse_3d_m_s, g.std.v_rmse_3d_m_s, s, pm)});
    }
  if (rows.size() == 1) rows.clear();
  return rows;
}

}  // namespace

std::string velocity_markdown(const ExperimentResults& r) {
  const auto rows = velocity_rows(r, "±");
  std::string out;
  for (size_t i = 0; i < rows.size(); ++i) {
    out += "|";
    for (const std::string& c : rows[i])
      out += " " + c + " |";
    out += "\n";
    if (i == 0) out += "|---|---|---|---|---|---|\n";
  }
  return out;
}

std::string velocity_text(const ExperimentResults& r) {
  const auto rows = velocity_rows(r, "+-");
  if (rows.empty()) return "";
  std::vector<size_t> w(rows[0].size(), 0);
  for (const auto& row : rows)
    for (size_t k = 0; k < row.size(); ++k)
      w[k] = std::max(w[k], row[k].size());
  std::string out = "velocity error (estimate - reference, ENU, m/s)\n";
  for (size_t i = 0; i < rows.size(); ++i) {
    for (size_t k = 0; k < rows[i].size(); ++k)
      out += (k < 2 ? fmt::format("{:<{}}", rows[i][k], w[k])
                    : fmt::format("{:>{}}", rows[i][k], w[k])) +
             (k + 1 < rows[i].size() ? "  " : "");
    out += "\n";
    if (i == 0) {
      size_t total = 0;
      for (size_t x : w)
        total += x + 2;
      out += std::string(total - 2, '-') + "\n";
    }
  }
  return out;
}

}  // namespace plnav
