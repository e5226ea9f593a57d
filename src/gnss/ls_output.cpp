#include "plnav/gnss/ls_output.hpp"

#include <cmath>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "plnav/core/geodesy.hpp"
#include "plnav/gnss/clock_jumps.hpp"

namespace plnav {
namespace {

/// RTKLIB writes an off-diagonal covariance c as sign(c) sqrt(|c|) (m).
double rtklib_signed_sqrt(double c) {
  return c < 0.0 ? -std::sqrt(-c) : std::sqrt(c);
}

}  // namespace

bool ls_epoch_written(const LsEpochResult& e, const LsOutputOptions& o) {
  return has_position(e.status) && !(o.max_pdop > 0.0 && !(e.solution.dop.pdop <= o.max_pdop));
}

void write_ls_csv(std::ostream& os, const LsRun& run, const LsOutputOptions& o) {
  os << "gps_week,gps_tow_s,x_m,y_m,z_m,lat_deg,lon_deg,h_m,cxx,cyy,czz,cxy,cxz,cyz,clock_m,"
        "n_sat,n_pl,gdop,pdop,hdop,vdop,status,chi2,redundancy,used\n";
  std::string line;
  for (const LsEpochResult& e : run.epochs) {
    line.clear();
    auto out = std::back_inserter(line);
    fmt::format_to(out, "{},{:.3f},", e.time.week, e.time.tow_s);
    const LsSolution& s = e.solution;
    if (ls_epoch_written(e, o)) {
      const Eigen::Vector3d& p = s.p_ecef_m;
      const Llh llh = llh_from_ecef(p);
      const Eigen::Matrix3d C = s.position_covariance();
      fmt::format_to(out, "{:.4f},{:.4f},{:.4f},{:.9f},{:.9f},{:.4f},", p.x(), p.y(), p.z(),
                     llh.lat_deg, llh.lon_deg, llh.h_m);
      fmt::format_to(out, "{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.4f},", C(0, 0), C(1, 1),
                     C(2, 2), C(0, 1), C(0, 2), C(1, 2), s.clock_m);
      fmt::format_to(out, "{},{},{:.3f},{:.3f},{:.3f},{:.3f},{},{:.3f},{},", s.n_sat, s.n_pl,
                     s.dop.gdop, s.dop.pdop, s.dop.hdop, s.dop.vdop, to_string(e.status), s.chi2,
                     s.redundancy);
      for (size_t k = 0; k < s.residuals.size(); ++k)
        fmt::format_to(out, "{}{}", k ? " " : "", s.residuals[k].id.to_string());
      line += '\n';
    } else {
      const char* status = has_position(e.status) ? kPdopAboveMaxStatus : to_string(e.status);
      fmt::format_to(out, ",,,,,,,,,,,,,{},{},,,,,{},,,\n", s.n_sat, s.n_pl, status);
    }
    os << line;
  }
}

void write_ls_pos(std::ostream& os, const LsRun& run, const PosHeaderInfo& info,
                  const LsOutputOptions& o) {
  os << "% program   : plnav ls\n";
  for (const auto& f : info.input_files)
    os << "% inp file  : " << f << "\n";
  os << "% pos mode  : " << info.mode << "\n";
  os << fmt::format("% elev mask : {:.1f} deg\n", info.elev_mask_deg);
  os << "% (lat/lon/height=WGS84/ellipsoidal,Q=1:fix,2:float,3:sbas,4:dgps,5:single,6:ppp,ns=# of "
        "satellites)\n";
  os << "%  GPST                  latitude(deg) longitude(deg)  height(m)   Q  ns   sdn(m)   "
        "sde(m)   sdu(m)  sdne(m)  sdeu(m)  sdun(m) age(s)  ratio\n";
  const int q = run.single_difference ? 4 : 5;
  for (const LsEpochResult& e : run.epochs) {
    if (!ls_epoch_written(e, o)) continue;
    const LsSolution& s = e.solution;
    const Llh llh = llh_from_ecef(s.p_ecef_m);
    const Eigen::Matrix3d R = rot_enu_from_ecef(llh);
    const Eigen::Matrix3d C = R * s.position_covariance() * R.transpose();  // E, N, U
    // RTKLIB order: sdn sde sdu sdne sdeu sdun.
    os << fmt::format(
        "{} {:14.9f} {:14.9f} {:10.4f} {:3d} {:3d} {:8.4f} {:8.4f} {:8.4f} {:8.4f} "
        "{:8.4f} {:8.4f} {:6.2f} {:6.1f}\n",
        e.time.to_string(3), llh.lat_deg, llh.lon_deg, llh.h_m, q, s.n_sat + s.n_pl,
        std::sqrt(C(1, 1)), std::sqrt(C(0, 0)), std::sqrt(C(2, 2)), rtklib_signed_sqrt(C(1, 0)),
        rtklib_signed_sqrt(C(0, 2)), rtklib_signed_sqrt(C(2, 1)), 0.0, 0.0);
  }
}

void write_ls_summary(std::ostream& os, const LsRun& run,
                      const std::map<std::string, long>& reader_skips) {
  double sum[4] = {0, 0, 0, 0};
  long n = 0;
  for (const auto& e : run.epochs) {
    if (!has_position(e.status) || !e.solution.dop.valid()) continue;
    const Dop& d = e.solution.dop;
    sum[0] += d.gdop, sum[1] += d.pdop, sum[2] += d.hdop, sum[3] += d.vdop;
    ++n;
  }
  os << fmt::format("plnav ls: {} mode, {} rover epochs\n",
                    run.single_difference ? "single-difference" : "SPP", run.epochs.size());
  for (const auto& [k, v] : run.epochs_by_status)
    os << fmt::format("  epochs {:<18} {}\n", k, v);
  if (n > 0) {
    os << fmt::format(
        "  mean DOP over {} epochs: GDOP {:.2f} PDOP {:.2f} HDOP {:.2f} VDOP {:.2f}\n", n,
        sum[0] / n, sum[1] / n, sum[2] / n, sum[3] / n);
  }
  for (const auto& [k, v] : run.skipped_signals)
    os << fmt::format("  signals skipped {:<24} {}\n", k, v);
  for (const auto& [k, v] : reader_skips)
    os << fmt::format("  reader skipped {:<25} {}\n", k, v);
  // Receiver clock jumps: steps of ~n·c·1 ms in the clock of the epochs with a position
  // (docs/ls.md "Receiver clock jumps"); LS itself is unaffected (it solves a clock per epoch).
  std::vector<double> t_s, clock_m;
  for (const auto& e : run.epochs)
    if (has_position(e.status)) {
      t_s.push_back(e.time.seconds());
      clock_m.push_back(e.solution.clock_m);
    }
  os << fmt::format("  receiver clock jumps (1 ms steps of the LS clock) {}\n",
                    describe_clock_jumps(clock_jumps_in_series(t_s, clock_m)));
  os << fmt::format("  ionosphere (Klobuchar) coefficients: {}\n",
                    run.iono_source.empty() ? "not_used" : run.iono_source);
  if (run.epochs_without_iono > 0)
    os << fmt::format(
        "  warning: {} epochs solved WITHOUT the ionosphere correction (no ION ALPHA/BETA or "
        "GPSA/GPSB in the nav file(s); give --iono-coeffs a0,a1,a2,a3,b0,b1,b2,b3, or --no-iono "
        "to say so)\n",
        run.epochs_without_iono);
}

}  // namespace plnav
