// The `fgo:` and `ls:` values of an experiment as tables: fgo's own keys, the fgo module's
// run-file sections (fgo::fuse_schema, filtered to the ones an experiment accepts) and the
// printed LS options.
#include <algorithm>

#include "experiment_keys.hpp"
#include "plnav/core/constants.hpp"
#include "plnav/fgo/config.hpp"
#include "plnav/rinex/obs_types.hpp"

namespace plnav::exp::experiment_keys {

namespace {

using schema::Visitor;

/// Passes the kFuseSections keys of fuse_schema (and everything inside them) on to an inner
/// visitor and drops the others (imu, positions, init, output, coupling, gnss). At the top,
/// `when` is ignored: an experiment's tight section prints whether or not TC runs.
class FuseSectionFilter final : public Visitor {
 public:
  explicit FuseSectionFilter(Visitor& inner) : inner_(inner) {}

  void section(std::string_view name, const std::function<void()>& body) override {
    if (depth_ > 0) return inner_.section(name, body);
    if (!kept(name)) return;
    inner_.section(name, [&] {
      ++depth_;
      body();
      --depth_;
    });
  }
  void when(bool relevant, const std::function<void()>& body) override {
    if (depth_ > 0) return inner_.when(relevant, body);
    body();
  }
  void number(std::string_view name, double& field, const yaml::Range& range, std::string_view unit,
              std::string_view doc) override {
    if (pass(name)) inner_.number(name, field, range, unit, doc);
  }
  void scaled(std::string_view name, double& si_field, const schema::Scale& scale,
              const yaml::Range& range, std::string_view unit, std::string_view doc) override {
    if (pass(name)) inner_.scaled(name, si_field, scale, range, unit, doc);
  }
  void integer(std::string_view name, int& field, long min, long max, std::string_view unit,
               std::string_view doc) override {
    if (pass(name)) inner_.integer(name, field, min, max, unit, doc);
  }
  void boolean(std::string_view name, bool& field, std::string_view doc) override {
    if (pass(name)) inner_.boolean(name, field, doc);
  }
  void text(std::string_view name, std::string& field, std::string_view doc) override {
    if (pass(name)) inner_.text(name, field, doc);
  }
  void path(std::string_view name, std::string& field, std::string_view doc) override {
    if (pass(name)) inner_.path(name, field, doc);
  }
  void vec3(std::string_view name, Eigen::Vector3d& field, const yaml::Range& range,
            std::string_view unit, std::string_view doc) override {
    if (pass(name)) inner_.vec3(name, field, range, unit, doc);
  }
  void int_list(std::string_view name, std::vector<int>& field, long min, long max,
                std::string_view doc) override {
    if (pass(name)) inner_.int_list(name, field, min, max, doc);
  }
  void custom(std::string_view name, const schema::Custom& key) override {
    if (pass(name)) inner_.custom(name, key);
  }
  void choice_index(std::string_view name, const std::vector<std::string_view>& words, int& index,
                    std::string_view doc) override {
    if (pass(name)) inner_.choice_index(name, words, index, doc);
  }

 private:
  static bool kept(std::string_view name) {
    return std::find(kFuseSections.begin(), kFuseSections.end(), name) != kFuseSections.end();
  }
  bool pass(std::string_view name) const { return depth_ > 0 || kept(name); }
  Visitor& inner_;
  int depth_ = 0;
};

YAML::Node flow_list() {
  YAML::Node n(YAML::NodeType::Sequence);
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

double rad_of_deg(double x) {
  return x * kDegToRad;
}
double deg_of_rad(double x) {
  return x * kRadToDeg;
}

}  // namespace

void fgo_own_keys(Visitor& v, FgoSettings& f) {
  v.choice("init", f.init_from_truth, {{"truth", true}, {"auto", false}},
           "`auto`: automatic initialisation on the LS fixes, as a user's `plnav fuse` run "
           "(docs/fgo.md \"Initialisation\"); `truth`: the truth at the first LS epoch with the "
           "configured `prior` (the paper's evaluation). Not the run file's `init` section");
  v.boolean("tc", f.tc,
            "also run the tightly coupled smoother (without a base: undifferenced, TC-UD)");
  v.choice("tc_solver", f.tc_fixed_lag, {{"batch", false}, {"fixed-lag", true}},
           "the TC row's smoother: `batch` over the recording, or `fixed-lag` (the causal "
           "states of the real-time window, solver.window_nodes; carrier phase: \"Carrier "
           "phase in the fixed lag\")");
  v.boolean("ablations", f.ablations,
            "add the `lc_doppler` and `tc_no_doppler` rows per configuration (\"Ablations\")");
}

void fgo_keys(Visitor& v, FgoSettings& f) {
  fgo_own_keys(v, f);
  fgo::FuseConfig c;
  c.fgo = f.options;
  c.tight = f.tight;
  FuseSectionFilter filter(v);
  fgo::fuse_schema(filter, c);
  f.options = c.fgo;
  f.tight = c.tight;
}

YAML::Node fgo_node(const FgoSettings& f) {
  if (!f.enabled) return YAML::Node("false");
  FgoSettings copy = f;
  schema::YamlWrite out;
  fgo_keys(out, copy);
  return YAML::Load(out.str());
}

YAML::Node ls_node(const Experiment& e) {
  const LsRunOptions& o = e.ls;
  YAML::Node n(YAML::NodeType::Map);
  n["max_gps"] = std::to_string(o.selection.max_gps);
  n["elevation_mask_deg"] =
      schema::scaled_text(o.selection.elev_mask_rad, {rad_of_deg, deg_of_rad});
  std::string codes;
  for (const ObsCode& c : o.codes) {
    if (!codes.empty()) codes.push_back(',');
    codes.append(c.data(), c.size());
  }
  n["code"] = codes;
  n["systems"] = o.selection.systems;
  n["sat_sigma_a_m"] = schema::number_node(o.ls.sat_sigma_a_m);
  n["sat_sigma_b_m"] = schema::number_node(o.ls.sat_sigma_b_m);
  n["pl_sigma_m"] = schema::number_node(o.ls.pl_sigma_m);
  n["chi2"] = o.ls.chi2_mode == Chi2Mode::kOff    ? "off"
              : o.ls.chi2_mode == Chi2Mode::kFlag ? "flag"
                                                  : "reject";
  n["chi2_false_alarm"] = schema::number_node(o.ls.chi2_false_alarm);
  n["chi2_flagged"] = to_string(e.chi2_flagged);
  if (o.klobuchar_override.valid) {
    YAML::Node k = flow_list();
    for (const auto* part : {&o.klobuchar_override.alpha, &o.klobuchar_override.beta})
      for (const double c : *part)
        k.push_back(schema::number_node(c));
    n["iono_coeffs"] = k;
  }
  n["estimate_pl_bias"] = o.estimate_pl_bias ? "true" : "false";
  n["smoothing_epochs"] = std::to_string(o.smoothing_epochs);
  return n;
}

}  // namespace plnav::exp::experiment_keys
