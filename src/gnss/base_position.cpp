#include "plnav/gnss/base_position.hpp"

#include <fmt/format.h>

#include "plnav/core/error.hpp"
#include "plnav/core/geodesy.hpp"
#include "plnav/core/limits.hpp"

namespace plnav {

void check_base_position(const Eigen::Vector3d& given_ecef_m, const RinexObsHeader& header,
                         const std::string& base_file, const BasePositionSource& source) {
  if (!header.has_approx_position || header.approx_position_ecef_m.isZero()) return;
  const Eigen::Vector3d& hdr = header.approx_position_ecef_m;
  const double d_m = (given_ecef_m - hdr).norm();
  if (d_m <= limits::kMaxBaseHeaderOffset_m) return;
  const Llh g = llh_from_ecef(given_ecef_m), h = llh_from_ecef(hdr);
  const std::string msg = fmt::format(
      "{}: the base position ({:.7f} deg, {:.7f} deg, {:.1f} m) is {:.1f} km from the APPROX "
      "POSITION XYZ of {} ({:.7f} deg, {:.7f} deg, {:.1f} m); more than {:g} km apart is a "
      "wrong station or a sign slip (docs/limits.md), and every solution would be shifted by "
      "it. Correct the position, or the header if it is the header that is wrong",
      source.what, g.lat_deg, g.lon_deg, g.h_m, d_m / 1e3, base_file, h.lat_deg, h.lon_deg, h.h_m,
      limits::kMaxBaseHeaderOffset_m / 1e3);
  if (source.file.empty()) throw InputError(msg);
  throw InputError(source.file, source.line, msg);
}

}  // namespace plnav
