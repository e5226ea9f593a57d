// Markdown and aligned-text rendering of the experiment tables (cell_table.hpp).
#include "cell_table.hpp"

#include <algorithm>

#include <fmt/format.h>

namespace plnav::eval_detail {

std::string mean_cell(double mean, double sd, bool with_std, const char* pm, int decimals) {
  if (!std::isfinite(mean)) return "-";
  if (!with_std) return fmt::format("{:.{}f}", mean, decimals);
  return fmt::format("{:.{}f} {} {:.{}f}", mean, decimals, pm, sd, decimals);
}

std::string markdown_table(const CellRows& rows) {
  std::string out;
  for (size_t i = 0; i < rows.size(); ++i) {
    out += "|";
    for (const std::string& c : rows[i])
      out += " " + c + " |";
    out += "\n";
    if (i == 0) {
      out += "|";
      for (size_t k = 0; k < rows[0].size(); ++k)
        out += "---|";
      out += "\n";
    }
  }
  return out;
}

std::string text_table(const CellRows& rows, const std::function<bool(size_t)>& left) {
  std::string out;
  if (rows.empty()) return out;
  std::vector<size_t> w(rows[0].size(), 0);
  for (const auto& row : rows)
    for (size_t k = 0; k < row.size(); ++k)
      w[k] = std::max(w[k], row[k].size());
  for (size_t i = 0; i < rows.size(); ++i) {
    for (size_t k = 0; k < rows[i].size(); ++k)
      out += (left(k) ? fmt::format("{:<{}}", rows[i][k], w[k])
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

}  // namespace plnav::eval_detail
