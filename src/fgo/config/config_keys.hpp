#pragma once
// Helpers shared by the run-file schema's files (config_schema.cpp, config_tight_schema.cpp).

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "plnav/core/schema.hpp"
#include "plnav/fgo/config.hpp"

namespace plnav::fgo::fuse_keys {

/// Range of the robust-loss scales (in sigmas) and of tight.pseudorange_sigma_scale: a loss
/// scale below 1e-3 sigma treats every residual as an outlier; a sigma scale below 1e-3 claims
/// a thousandth of the class's code sigma (1e-300 made Ceres' first evaluation fail).
inline constexpr double kMinSigmaScale = 1e-3;
inline constexpr double kMaxSigmaScale = 1e6;
/// The docs range of an LLH key (yaml::read_position's checks of a geodetic position).
inline constexpr std::string_view kLlhRange =
    "\\|lat\\| <= 90, \\|lon\\| <= 360, h in [-1000, 50000]";

/// [x, y, z] as a flow YAML list of shortest round-trip numbers.
YAML::Node vec3_node(const Eigen::Vector3d& v);
/// [lat deg, lon deg, ellipsoidal height m] of key in map, read by yaml::read_position (the one
/// position reader; geodetic form only) within limits.hpp (a latitude beyond 90 deg aborted
/// Ceres, a height of 1e9 m made the initial state meaningless).
Eigen::Vector3d read_llh(const yaml::Reader& r, const YAML::Node& map, const std::string& key);
/// gnss.base_llh_deg_m or gnss.base_xyz_m (exactly one, or neither) of the gnss section, read
/// by yaml::read_position: both given is an InputError at the later key's line.
void read_base_position(const yaml::Reader& r, const YAML::Node& gnss, GnssInputs& g);
/// An LLH key stored in v; has (if given) says whether the file gave it (absent: not
/// printed), line receives the key's line.
schema::Custom llh(const std::string& key, Eigen::Vector3d& v, std::string_view doc,
                   bool* has = nullptr, long* line = nullptr);
/// A withhold key (positions.withhold, gnss.withhold): a list of {start_s, duration_s} windows
/// into spans, not printed when empty; doc is the key's docs line.
schema::Custom withhold_key(std::vector<WithholdSpan>& spans, std::string_view doc);
/// The robust_loss key of a section.
void loss_key(schema::Visitor& v, RobustLoss& loss, std::string_view doc);
/// A file name relative to the YAML file (as schema::YamlRead::path resolves it).
std::string file_of(const yaml::Reader& r, const YAML::Node& n, const std::string& what);
/// The inverse of a linear unit conversion to SI (exact enough for schema::scaled_text, which
/// looks for the text that converts back exactly).
template <double (*to_si)(double)>
double inverse(double si) {
  return si / to_si(1.0);
}
/// The imu and noise sections (config_imu_schema.cpp).
void imu_section(schema::Visitor& v, FuseConfig& c);
void noise_section(schema::Visitor& v, ImuNoise& nz);
/// coupling, gnss and tight (config_tight_schema.cpp).
void tight_sections(schema::Visitor& v, FuseConfig& c);

}  // namespace plnav::fgo::fuse_keys
