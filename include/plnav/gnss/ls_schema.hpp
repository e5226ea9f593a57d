#pragma once
/// @file ls_schema.hpp
/// The one declaration of the least-squares options (docs/ls.md "LS options"): name, field,
/// unit, range, doc line, and the `plnav ls` option name. Read by the fuse run file's `gnss:`
/// section (the shared keys), the experiment's `ls:` section and `plnav ls`'s command line
/// (apps/plnav/schema_cli.hpp), all from the defaults below, so the three cannot disagree.

#include <string>
#include <string_view>

#include "plnav/core/schema.hpp"
#include "plnav/gnss/least_squares.hpp"
#include "plnav/gnss/ls_epoch.hpp"
#include "plnav/gnss/receiver_class.hpp"
#include "plnav/gnss/selection.hpp"

namespace plnav {

/// The values of the LS keys. The defaults are the estimator's (one for all readers); the
/// sigmas default to the receiver class pair's (set_class_defaults before reading).
struct LsKeys {
  std::string code = "C1C";  ///< pseudorange code(s) by preference, "C1C" or "C1C,C1X"
  int max_gps = 0;           ///< N highest GPS satellites; 0 = all above the mask
  double elevation_mask_deg = kDefaultElevationMaskDeg;          ///< deg
  double sat_sigma_a_m = default_receiver_pair().sat_sigma_a_m;  ///< m, undifferenced
  double sat_sigma_b_m = default_receiver_pair().sat_sigma_b_m;  ///< m
  double pl_sigma_m = default_receiver_pair().pl_sigma_m;        ///< m
  std::string systems = "G";                                     ///< RINEX system letters
  Chi2Mode chi2 = LsOptions{}.chi2_mode;
  double chi2_false_alarm = LsOptions{}.chi2_false_alarm;  ///< probability, (0, 1)
  bool estimate_pl_bias = false;                           ///< GPS-PL inter-system bias state
  int smoothing_epochs = 0;                                ///< Hatch filter length; 0 = off
  /// Klobuchar a0..a3, b0..b3 instead of the nav header's (invalid: the header's).
  KlobucharCoefficients iono_coeffs;
};

/// The sigmas of a receiver class pair as the defaults of k's weighting keys.
void set_class_defaults(LsKeys& k, const ReceiverPairDefaults& d);

/// The keys every LS reader has (fuse `gnss:`, experiment `ls:`, plnav ls), in two parts so
/// fuse can put its `pls` key between them: code, max_gps, elevation_mask_deg ...
void ls_selection_keys(schema::Visitor& v, LsKeys& k);
/// ... and sat_sigma_a_m, sat_sigma_b_m, pl_sigma_m, iono_coeffs (the model a row's weight
/// and correction use). That a and b are not both 0 is each reader's cross-key check (it knows
/// the line to name).
void ls_weighting_keys(schema::Visitor& v, LsKeys& k);
inline void ls_shared_keys(schema::Visitor& v, LsKeys& k) {
  ls_selection_keys(v, k);
  ls_weighting_keys(v, k);
}
/// The keys of a standalone LS run (experiment `ls:`, plnav ls; TC has its own):
/// systems, chi2, chi2_false_alarm, estimate_pl_bias, smoothing_epochs.
void ls_run_keys(schema::Visitor& v, LsKeys& k);
/// Both, in that order.
inline void ls_schema(schema::Visitor& v, LsKeys& k) {
  ls_shared_keys(v, k);
  ls_run_keys(v, k);
}

/// `plnav ls`'s option name of a key ("--sigma-a" for sat_sigma_a_m): the names the command
/// had before the schema, kept; a key without an alias is `--` + its name with '-' for '_'.
std::string ls_cli_name(std::string_view key);

/// The fields of k into o (codes parsed; what names the code key in messages).
void apply_ls_keys(const LsKeys& k, LsRunOptions& o, const std::string& what = "code");
/// The docs table of ls_schema (docs/ls.md, BEGIN GENERATED ls keys).
std::string ls_keys_markdown();

}  // namespace plnav
