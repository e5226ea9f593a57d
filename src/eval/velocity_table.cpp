// The velocity error table of an experiment (results.hpp, docs/evaluate.md "Velocity error").
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "cell_table.hpp"
#include "plnav/eval/results.hpp"

namespace plnav {

namespace {

using eval_detail::mean_cell;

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
                      mean_cell(g.mean.v_rmse_2d_m_s, g.std.v_rmse_2d_m_s, s, pm, 3),
                      mean_cell(g.mean.v_max_2d_m_s, g.std.v_max_2d_m_s, s, pm, 3),
                      mean_cell(g.mean.v_rmse_3d_m_s, g.std.v_rmse_3d_m_s, s, pm, 3)});
    }
  if (rows.size() == 1) rows.clear();
  return rows;
}

}  // namespace

std::string velocity_markdown(const ExperimentResults& r) {
  return eval_detail::markdown_table(velocity_rows(r, "±"));
}

std::string velocity_text(const ExperimentResults& r) {
  const auto rows = velocity_rows(r, "+-");
  if (rows.empty()) return "";
  return "velocity error (estimate - reference, ENU, m/s)\n" +
         eval_detail::text_table(rows, [](size_t k) { return k < 2; });
}

}  // namespace plnav
