#include "plnav/eval/results.hpp"
#include "cell_table.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "plnav/core/error.hpp"

namespace plnav {

namespace {

// Table order and labels of the algorithms plnav run writes; any other key sorts after them
// and is shown upper-cased.
struct KnownAlg {
  const char* key;
  const char* label;
};
constexpr KnownAlg kKnownAlgs[] = {
    {"ls", "LS"}, {"fgo", "FGO"}, {"lc_doppler", "LC+D"}, {"tc", "TC"}, {"tc_no_doppler", "TC-D"}};

}  // namespace

std::string algorithm_label(const std::string& alg) {
  for (const KnownAlg& k : kKnownAlgs)
    if (alg == k.key) return k.label;
  std::string s = alg;
  for (char& ch : s)
    ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  return s;
}

int algorithm_rank(const std::string& alg) {
  int i = 0;
  for (const KnownAlg& k : kKnownAlgs) {
    if (alg == k.key) return i;
    ++i;
  }
  return i;
}

AlgResult& ConfigurationResult::alg(const std::string& n) {
  for (AlgResult& a : algs)
    if (a.alg == n) return a;
  algs.push_back(AlgResult{n, {}, {}});
  return algs.back();
}

const AlgResult* ConfigurationResult::find_alg(const std::string& n) const {
  for (const AlgResult& a : algs)
    if (a.alg == n) return &a;
  return nullptr;
}

ConfigurationResult& ExperimentResults::configuration(const std::string& n,
                                                      const std::vector<std::string>& signals) {
  for (ConfigurationResult& c : configurations)
    if (c.name == n) return c;
  configurations.push_back(ConfigurationResult{n, signals, {}});
  return configurations.back();
}

int ExperimentResults::seeds() const {
  size_t n = 0;
  for (const auto& c : configurations)
    for (const auto& a : c.algs)
      n = std::max(n, a.per_seed.size());
  return static_cast<int>(n);
}

namespace {

// The scalar metrics, by JSON key, for generic loops (aggregation, JSON, CSV).
struct Field {
  const char* key;
  double Metrics::*member;
};
constexpr Field kFields[] = {
    {"mae_2d_m", &Metrics::mae_2d_m},         {"max_2d_m", &Metrics::max_2d_m},
    {"rmse_2d_m", &Metrics::rmse_2d_m},       {"p95_2d_m", &Metrics::p95_2d_m},
    {"mae_3d_m", &Metrics::mae_3d_m},         {"max_3d_m", &Metrics::max_3d_m},
    {"rmse_3d_m", &Metrics::rmse_3d_m},       {"p95_3d_m", &Metrics::p95_3d_m},
    {"mean_pdop", &Metrics::mean_pdop},       {"mean_hdop", &Metrics::mean_hdop},
    {"mean_vdop", &Metrics::mean_vdop},       {"v_rmse_2d_m_s", &Metrics::v_rmse_2d_m_s},
    {"v_max_2d_m_s", &Metrics::v_max_2d_m_s}, {"v_rmse_3d_m_s", &Metrics::v_rmse_3d_m_s}};

void mean_std(const std::vector<double>& v, double& mean, double& sd) {
  double s = 0;
  int n = 0;
  for (double x : v)
    if (std::isfinite(x)) s += x, ++n;
  if (n == 0) {
    mean = sd = Metrics::kNaN;
    return;
  }
  mean = s / n;
  double q = 0;
  for (double x : v)
    if (std::isfinite(x)) q += (x - mean) * (x - mean);
  sd = n > 1 ? std::sqrt(q / (n - 1)) : 0.0;
}

nlohmann::json num(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json();
}

}  // namespace

AggregatedMetrics aggregate(const std::vector<Metrics>& ps) {
  AggregatedMetrics a;
  a.seeds = static_cast<int>(ps.size());
  if (ps.empty()) return a;
  std::vector<double> v(ps.size());
  for (const Field& f : kFields) {
    for (size_t i = 0; i < ps.size(); ++i)
      v[i] = ps[i].*f.member;
    mean_std(v, a.mean.*f.member, a.std.*f.member);
  }
  for (int k = 0; k < 3; ++k) {
    for (size_t i = 0; i < ps.size(); ++i)
      v[i] = ps[i].mean_enu_m[k];
    mean_std(v, a.mean.mean_enu_m[k], a.std.mean_enu_m[k]);
    for (size_t i = 0; i < ps.size(); ++i)
      v[i] = ps[i].v_mean_enu_m_s[k];
    mean_std(v, a.mean.v_mean_enu_m_s[k], a.std.v_mean_enu_m_s[k]);
  }
  double e = 0, o = 0, ve = 0;
  for (const Metrics& m : ps)
    e += m.epochs, o += m.outside_truth, ve += m.v_epochs;
  a.mean.epochs = std::lround(e / ps.size());
  a.mean.outside_truth = std::lround(o / ps.size());
  a.mean.v_epochs = std::lround(ve / ps.size());
  return a;
}

namespace {

// The algorithm whose DOPs describe the configuration: the first that has any.
AggregatedMetrics config_dop(const ConfigurationResult& c) {
  for (const AlgResult& a : c.algs) {
    AggregatedMetrics g = aggregate(a.per_seed);
    if (std::isfinite(g.mean.mean_pdop)) return g;
  }
  return c.algs.empty() ? AggregatedMetrics{} : aggregate(c.algs.front().per_seed);
}

nlohmann::json vec_json(const Eigen::Vector3d& v) {
  return {num(v.x()), num(v.y()), num(v.z())};
}

nlohmann::json metrics_json(const Metrics& m) {
  nlohmann::json j;
  j["epochs"] = m.epochs;
  j["outside_truth"] = m.outside_truth;
  for (const Field& f : kFields)
    j[f.key] = num(m.*f.member);
  j["mean_enu_m"] = vec_json(m.mean_enu_m);
  j["v_epochs"] = m.v_epochs;
  j["v_mean_enu_m_s"] = vec_json(m.v_mean_enu_m_s);
  return j;
}

double number_or_nan(const nlohmann::json& j) {
  return j.is_number() ? j.get<double>() : Metrics::kNaN;
}

// A 3-vector key of a metrics object (NaN where absent or null).
void vec_from_json(const nlohmann::json& j, const char* key, Eigen::Vector3d& out) {
  if (j.contains(key) && j.at(key).is_array() && j.at(key).size() == 3)
    for (int i = 0; i < 3; ++i)
      out[i] = number_or_nan(j.at(key)[static_cast<size_t>(i)]);
}

Metrics metrics_from_json(const nlohmann::json& j, const std::string& file) {
  if (!j.is_object() || !j.contains("epochs"))
    throw InputError(file, 0, "results.json: a per_seed entry is not a metrics object");
  Metrics m;
  m.epochs = j.at("epochs").get<long>();
  m.outside_truth = j.value("outside_truth", 0L);
  for (const Field& f : kFields)
    m.*f.member = j.contains(f.key) ? number_or_nan(j.at(f.key)) : Metrics::kNaN;
  vec_from_json(j, "mean_enu_m", m.mean_enu_m);
  m.v_epochs = j.value("v_epochs", 0L);
  vec_from_json(j, "v_mean_enu_m_s", m.v_mean_enu_m_s);
  return m;
}

}  // namespace

namespace {

// The seed numbers of one algorithm's per_seed array: all or none (then empty), no repeats.
std::vector<uint64_t> seeds_from_json(const nlohmann::json& per_seed, const std::string& where,
                                      const std::string& file) {
  std::vector<uint64_t> seeds;
  size_t with = 0;
  for (const nlohmann::json& m : per_seed) {
    if (!m.is_object() || !m.contains("seed")) continue;
    const nlohmann::json& s = m.at("seed");
    // Parsed text gives non-negative integers as unsigned; a document built in memory may hold
    // them signed.
    if (!s.is_number_integer() || (!s.is_number_unsigned() && s.get<int64_t>() < 0))
      throw InputError(file, 0,
                       fmt::format("results.json: {}: a per_seed 'seed' is not a non-negative "
                                   "integer ({})",
                                   where, s.dump()));
    seeds.push_back(s.get<uint64_t>());
    ++with;
  }
  if (with != 0 && with != per_seed.size())
    throw InputError(file, 0,
                     fmt::format("results.json: {}: {} of {} per_seed entries carry a 'seed'",
                                 where, with, per_seed.size()));
  std::vector<uint64_t> sorted = seeds;
  std::sort(sorted.begin(), sorted.end());
  const auto dup = std::adjacent_find(sorted.begin(), sorted.end());
  if (dup != sorted.end())
    throw InputError(file, 0, fmt::format("results.json: {}: seed {} twice", where, *dup));
  return seeds;
}

}  // namespace

ExperimentResults results_from_json(const nlohmann::json& j, const std::string& file) {
  ExperimentResults r;
  try {
    r.experiment = j.at("experiment").get<std::string>();
    for (const nlohmann::json& jc : j.at("configurations")) {
      ConfigurationResult& c = r.configuration(jc.at("name").get<std::string>(),
                                               jc.at("signals").get<std::vector<std::string>>());
      // JSON objects keep no order: the table's order is ls, fgo, tc, then the others by name.
      std::vector<std::string> names;
      for (auto it = jc.begin(); it != jc.end(); ++it)
        if (it.value().is_object() && it.value().contains("per_seed")) names.push_back(it.key());
      const auto rank = [](const std::string& n) { return algorithm_rank(n); };
      std::stable_sort(names.begin(), names.end(), [&](const std::string& x, const std::string& y) {
        return rank(x) < rank(y);
      });
      for (const std::string& n : names) {
        AlgResult& a = c.alg(n);
        const nlohmann::json& ps = jc.at(n).at("per_seed");
        for (const nlohmann::json& m : ps)
          a.per_seed.push_back(metrics_from_json(m, file));
        a.seeds = seeds_from_json(ps, c.name + " " + n, file);
      }
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file, 0, std::string("not a plnav results.json: ") + e.what());
  }
  return r;
}

nlohmann::json results_json(const ExperimentResults& r) {
  const int seeds = r.seeds();
  const bool with_std = seeds > 1;
  nlohmann::json j;
  j["experiment"] = r.experiment;
  j["seeds"] = seeds;
  j["configurations"] = nlohmann::json::array();
  for (const ConfigurationResult& c : r.configurations) {
    nlohmann::json jc;
    jc["name"] = c.name;
    jc["signals"] = c.signals;
    const AggregatedMetrics d = config_dop(c);
    jc["epochs"] = d.mean.epochs;
    for (const char* k : {"mean_pdop", "mean_hdop", "mean_vdop"}) {
      for (const Field& f : kFields)
        if (std::string(f.key) == k) {
          jc[k] = num(d.mean.*f.member);
          if (with_std) jc[std::string(k) + "_std"] = num(d.std.*f.member);
        }
    }
    for (const AlgResult& a : c.algs) {
      const AggregatedMetrics g = aggregate(a.per_seed);
      nlohmann::json ja;
      ja["epochs"] = g.mean.epochs;
      ja["outside_truth"] = g.mean.outside_truth;
      for (const Field& f : kFields) {
        if (std::string(f.key).rfind("mean_", 0) == 0) continue;  // DOPs live one level up
        ja[f.key] = num(g.mean.*f.member);
        if (with_std) ja[std::string(f.key) + "_std"] = num(g.std.*f.member);
      }
      ja["mean_enu_m"] = vec_json(g.mean.mean_enu_m);
      ja["v_epochs"] = g.mean.v_epochs;
      ja["v_mean_enu_m_s"] = vec_json(g.mean.v_mean_enu_m_s);
      // Every seed's own metrics, so that results of separate jobs can be merged exactly
      // (results_from_json, plnav merge).
      ja["per_seed"] = nlohmann::json::array();
      // With --seeds each entry carries its seed number, so that merge can order the entries
      // of separate jobs by seed and refuse one seed twice.
      const bool seeded = !a.seeds.empty() && a.seeds.size() == a.per_seed.size();
      for (size_t i = 0; i < a.per_seed.size(); ++i) {
        nlohmann::json m = metrics_json(a.per_seed[i]);
        if (seeded) m["seed"] = a.seeds[i];
        ja["per_seed"].push_back(m);
      }
      jc[a.alg] = ja;
    }
    j["configurations"].push_back(jc);
  }
  return j;
}

namespace {

std::string cell(double mean, double sd, bool with_std, const char* pm) {
  return eval_detail::mean_cell(mean, sd, with_std, pm, 2);
}

// Table rows as cells: the first row of a configuration carries its name and DOPs.
std::vector<std::vector<std::string>> table_rows(const ExperimentResults& r, const char* pm) {
  const bool s = r.seeds() > 1;
  std::vector<std::vector<std::string>> rows;
  rows.push_back(
      {"signals", "PDOP", "HDOP", "VDOP", "alg", "2D MAE", "2D max", "3D MAE", "3D max"});
  for (const ConfigurationResult& c : r.configurations) {
    const AggregatedMetrics d = config_dop(c);
    bool first = true;
    for (const AlgResult& a : c.algs) {
      const AggregatedMetrics g = aggregate(a.per_seed);
      std::vector<std::string> row;
      if (first) {
        row = {c.name, cell(d.mean.mean_pdop, d.std.mean_pdop, s, pm),
               cell(d.mean.mean_hdop, d.std.mean_hdop, s, pm),
               cell(d.mean.mean_vdop, d.std.mean_vdop, s, pm)};
      } else {
        row = {"", "", "", ""};
      }
      first = false;
      row.push_back(algorithm_label(a.alg));
      row.push_back(cell(g.mean.mae_2d_m, g.std.mae_2d_m, s, pm));
      row.push_back(cell(g.mean.max_2d_m, g.std.max_2d_m, s, pm));
      row.push_back(cell(g.mean.mae_3d_m, g.std.mae_3d_m, s, pm));
      row.push_back(cell(g.mean.max_3d_m, g.std.max_3d_m, s, pm));
      rows.push_back(row);
    }
  }
  return rows;
}

}  // namespace

std::string results_markdown(const ExperimentResults& r) {
  return eval_detail::markdown_table(table_rows(r, "±"));
}

std::string results_text(const ExperimentResults& r) {
  return eval_detail::text_table(table_rows(r, "+-"), [](size_t k) { return k == 0 || k == 4; });
}

std::string results_csv(const ExperimentResults& r) {
  const bool s = r.seeds() > 1;
  std::string out = "configuration,alg,seeds,epochs,outside_truth";
  for (const Field& f : kFields) {
    out += fmt::format(",{}", f.key);
    if (s) out += fmt::format(",{}_std", f.key);
  }
  out += ",v_epochs\n";
  auto val = [](double x) { return std::isfinite(x) ? fmt::format("{:.4f}", x) : std::string(); };
  for (const ConfigurationResult& c : r.configurations)
    for (const AlgResult& a : c.algs) {
      const AggregatedMetrics g = aggregate(a.per_seed);
      out += fmt::format("{},{},{},{},{}", c.name, a.alg, g.seeds, g.mean.epochs,
                         g.mean.outside_truth);
      for (const Field& f : kFields) {
        out += ',';
        out += val(g.mean.*f.member);
        if (s) {
          out += ',';
          out += val(g.std.*f.member);
        }
      }
      out += fmt::format(",{}\n", g.mean.v_epochs);
    }
  return out;
}

void write_text_file(const std::string& path, const std::string& text) {
  std::ofstream os(path, std::ios::binary);
  if (!os)
    throw InputError(path, 0, std::string("cannot open for writing: ") + std::strerror(errno));
  os << text;
  // A short text stays in the stream buffer until close: only close() reports a full disk.
  os.close();
  if (!os) throw InputError(path, 0, std::string("write failed: ") + std::strerror(errno));
}

}  // namespace plnav
