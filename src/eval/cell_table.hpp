#pragma once
// Internal: a table of text cells (header row first) rendered as Markdown or as aligned text,
// for the results table and the velocity table of an experiment (results.cpp,
// velocity_table.cpp).
#include <cmath>
#include <functional>
#include <string>
#include <vector>

namespace plnav::eval_detail {

using CellRows = std::vector<std::vector<std::string>>;

/// "mean" or "mean pm sd" with the given decimals; "-" for a non-finite mean.
std::string mean_cell(double mean, double sd, bool with_std, const char* pm, int decimals);
/// One Markdown row per row, the separator under the header row.
std::string markdown_table(const CellRows& rows);
/// Columns padded to their widest cell, two spaces apart, left-aligned where left(column),
/// right-aligned elsewhere; a dashed line under the header row.
std::string text_table(const CellRows& rows, const std::function<bool(size_t)>& left);

}  // namespace plnav::eval_detail
