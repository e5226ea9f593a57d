// Sky per epoch, signal selection per (point, epoch) sample and the base normal matrices.
#include "plnav/plan/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <thread>

#include <Eigen/Dense>

#include "plnav/core/geodesy.hpp"
#include "plnav/gnss/least_squares.hpp"
#include "plnav/gnss/range_model.hpp"
#include "plnav/gnss/selection.hpp"
#include "sym4.hpp"

namespace plnav::plan {
namespace {

LsOptions ls_weights(const GeometryOptions& opt) {
  LsOptions ls;
  ls.sat_sigma_a_m = opt.sat_sigma_a_m;
  ls.sat_sigma_b_m = opt.sat_sigma_b_m;
  return ls;
}

/// Base state of one sample: the selected satellites and every fixed pseudolite.
SampleState sample_state(const Eigen::Vector3d& p, const Eigen::Matrix3d& R_enu_ecef,
                         const SkyEpoch& sky, const std::vector<Transmitter>& pls,
                         const GeometryOptions& opt, const LsOptions& ls, uint8_t& n_sats) {
  std::vector<SignalCandidate> cand;
  std::vector<const Eigen::Vector3d*> tx;
  cand.reserve(sky.sats.size() + pls.size());
  tx.reserve(cand.capacity());
  for (const SkySat& s : sky.sats) {
    // The same formula as elevation_azimuth() (core/geodesy), with the rotation computed once
    // per point instead of once per satellite.
    const Eigen::Vector3d enu = R_enu_ecef * (s.elevation_ecef_m - p);
    const double el = std::atan2(enu.z(), std::hypot(enu.x(), enu.y()));
    if (!opt.rover_sky.empty()) {
      double az = std::atan2(enu.x(), enu.y());
      if (az < 0.0) az += 2.0 * kPi;
      if (el < sector_mask_rad(opt.rover_sky, opt.elev_mask_rad, az)) continue;
    }
    SignalCandidate c;
    c.id = s.id;
    c.elevation_rad = el;
    cand.push_back(c);
    tx.push_back(&s.tx_ecef_m);
  }
  for (const Transmitter& pl : pls) {
    SignalCandidate c;
    c.kind = TransmitterKind::kPseudolite;
    c.pl_name = pl.id;
    cand.push_back(std::move(c));
    tx.push_back(&pl.ecef_m);
  }
  SelectionOptions sel;
  sel.systems = "G";
  sel.max_gps = opt.max_gps;
  sel.elev_mask_rad = opt.elev_mask_rad;
  sel.all_pls = true;
  SelectionCounts counts;
  const std::vector<size_t> keep = select_signals(cand, sel, counts);
  Eigen::Matrix4d N = Eigen::Matrix4d::Zero();
  n_sats = 0;
  int n_rows = 0;
  size_t pl_index = 0;
  for (size_t i : keep) {
    const Eigen::Vector3d d = *tx[i] - p;
    const double rho = d.norm();
    if (!(rho > 1e-3)) continue;  // a transmitter on the point: LS refuses it too
    Eigen::Vector4d g;
    g << -d / rho, 1.0;
    double w = 1.0;
    if (cand[i].kind == TransmitterKind::kSatellite) {
      ++n_sats;
      if (opt.weighted)
        w = 1.0 / std::pow(kSdSigmaFactor * satellite_sigma_m(ls, cand[i].elevation_rad), 2);
    } else {
      while (pls[pl_index].id != cand[i].pl_name)
        ++pl_index;
      w = pseudolite_weight(pls[pl_index], opt);
    }
    N.noalias() += w * g * g.transpose();
    ++n_rows;
  }
  return state_from_normal(N, n_rows);
}

}  // namespace

SkyEpoch sky_from_ephemeris(const EphemerisStore& store, const GpsTime& t,
                            const Eigen::Vector3d& ref_ecef_m) {
  SkyEpoch e;
  e.time = t;
  RangeModelOptions mo;
  mo.ionosphere = mo.troposphere = false;  // geometry only
  const KlobucharCoefficients no_iono;
  for (const SatId& sat : store.satellites()) {
    if (sat.sys != GnssSystem::kGps) continue;
    const RangePrediction pr = predict_satellite_range(store, no_iono, sat, t, ref_ecef_m, 0.0, mo);
    if (!pr) continue;
    e.sats.push_back({sat, pr.tx_ecef_rx_frame_m, pr.sat.position_ecef_m});
  }
  return e;
}

double pseudolite_weight(const Transmitter& pl, const GeometryOptions& opt) {
  if (!opt.weighted) return 1.0;
  const double s = kSdSigmaFactor * pl.sigma_m;
  return 1.0 / (s * s);
}

int resolve_threads(int threads) {
  if (threads > 0) return threads;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

void parallel_chunks(size_t n, int threads, const std::vector<size_t>& cumulative_cost,
                     const std::function<void(size_t, size_t, int)>& fn) {
  const int t = std::max(1, std::min<int>(resolve_threads(threads), static_cast<int>(n)));
  if (t <= 1) {
    if (n > 0) fn(0, n, 0);
    return;
  }
  // Boundaries: equal shares of the cumulative cost (cumulative_cost[i] = cost of items < i).
  std::vector<size_t> bounds(size_t(t) + 1, n);
  bounds[0] = 0;
  const bool by_cost = cumulative_cost.size() == n + 1;
  for (int k = 1; k < t; ++k) {
    if (by_cost) {
      const size_t target = cumulative_cost[n] * size_t(k) / size_t(t);
      bounds[size_t(k)] = static_cast<size_t>(
          std::lower_bound(cumulative_cost.begin(), cumulative_cost.end(), target) -
          cumulative_cost.begin());
      bounds[size_t(k)] = std::clamp(bounds[size_t(k)], bounds[size_t(k) - 1], n);
    } else {
      bounds[size_t(k)] = n * size_t(k) / size_t(t);
    }
  }
  std::vector<std::thread> pool;
  for (int k = 1; k < t; ++k)
    pool.emplace_back(fn, bounds[size_t(k)], bounds[size_t(k) + 1], k);
  fn(bounds[0], bounds[1], 0);
  for (auto& th : pool)
    th.join();
}

Geometry build_geometry(const std::vector<Eigen::Vector3d>& points_ecef_m,
                        const std::vector<SkyEpoch>& sky, bool own_epochs,
                        const std::vector<Transmitter>& fixed_pls, const GeometryOptions& opt,
                        int threads) {
  Geometry g;
  g.weighted = opt.weighted;
  g.points_ecef_m = points_ecef_m;
  const size_t np = points_ecef_m.size();
  g.up_ecef.resize(np);
  g.point_begin.resize(np + 1);
  for (size_t p = 0; p <= np; ++p)
    g.point_begin[p] = own_epochs ? p : p * sky.size();
  const size_t ns = g.point_begin[np];
  g.sample_epoch.resize(ns);
  g.sample_n_sats.resize(ns);
  g.base.resize(ns);
  const LsOptions ls = ls_weights(opt);
  parallel_chunks(np, threads, g.point_begin, [&](size_t b, size_t e, int) {
    for (size_t p = b; p < e; ++p) {
      const Eigen::Vector3d& x = points_ecef_m[p];
      const Eigen::Matrix3d R = rot_enu_from_ecef(llh_from_ecef(x));
      g.up_ecef[p] = R.row(2).transpose();
      for (size_t s = g.point_begin[p]; s < g.point_begin[p + 1]; ++s) {
        const size_t ep = own_epochs ? p : s - g.point_begin[p];
        g.sample_epoch[s] = static_cast<uint32_t>(ep);
        g.base[s] = sample_state(x, R, sky[ep], fixed_pls, opt, ls, g.sample_n_sats[s]);
      }
    }
  });
  return g;
}

}  // namespace plnav::plan
