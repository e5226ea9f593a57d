// Double differences of the RTK filter: groups of signals with one reference each (per system
// and band; pseudolites on GPS L1 join the GPS L1 group), the outlier gate, and the iterated
// extended Kalman update with the correlated DD covariance. Model: docs/rtk.md "The estimator".
#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "plnav/core/constants.hpp"
#include "plnav/core/median.hpp"
#include "rtk_engine.hpp"

namespace plnav::rtk {
namespace {

/// Two frequencies closer than this (Hz) are the same carrier (CDMA systems share a band).
constexpr double kEngSameFrequency_Hz = 1.0;
/// Group key of the pseudolites that share no frequency with GPS L1.
constexpr int kEngPlGroupBase = 990;
/// The iterated update relinearises while the range curvature over the step exceeds this (m).
constexpr double kEngIterationTol_m = 1e-4;
constexpr int kEngMaxIterations = 5;

}  // namespace

double RtkFilter::Impl::predicted_sd_m(int i, const Eigen::Vector3d& p_ecef_m,
                                       Eigen::Vector3d* d_dp) const {
  const CarrierSat& s = *sig_[i].sat;
  const Eigen::Vector3d los = s.tx_rover_ecef_m - p_ecef_m;
  const double r_rover = los.norm();
  const double r_base = (s.tx_base_ecef_m - base_ecef_m_).norm();
  if (d_dp != nullptr) *d_dp = -s.range_scale * los / r_rover;
  return s.range_scale * (r_rover - r_base) + s.tx_clock_sd_m;
}

void RtkFilter::Impl::form_groups() {
  groups_.clear();
  for (size_t i = 0; i < sig_.size(); ++i) {
    EngSignal& s = sig_[i];
    const double f_hz = s.sig->frequency_hz;
    int key = static_cast<int>(s.sat->id.sys) * 10 + s.sig->band;
    if (s.sat->pseudolite) {
      key = std::abs(f_hz - kFreqL1_Hz) < kEngSameFrequency_Hz
                ? static_cast<int>(GnssSystem::kGps) * 10 + 1
                : kEngPlGroupBase + s.sig->band;
    }
    int g = -1;
    for (size_t k = 0; k < groups_.size(); ++k) {
      if (groups_[k].sys_key == key) g = static_cast<int>(k);
    }
    if (g < 0) {
      groups_.push_back(EngGroup{key, f_hz, -1, -1});
      g = static_cast<int>(groups_.size()) - 1;
    }
    if (s.phase && std::abs(f_hz - groups_[g].frequency_hz) >= kEngSameFrequency_Hz) {
      s.phase = false;  // a DD ambiguity across carriers is no integer
      count("phase_frequency_mismatch");
    }
    s.group = g;
  }
}

void RtkFilter::Impl::gate(const CarrierEpoch& /*e*/) {
  // Per group, the SD residuals at the prior share the receiver clock difference; a signal
  // farther than max_innovation_m from the group's median is rejected at this epoch, and a
  // rejected phase restarts its arc (its ambiguity no longer fits).
  const Eigen::Vector3d p = x_.head<3>();
  std::vector<double> rp, rc, tmp;
  std::vector<double> res_phase(sig_.size(), 0.0), res_code(sig_.size(), 0.0);
  for (size_t g = 0; g < groups_.size(); ++g) {
    rp.clear();
    rc.clear();
    for (size_t i = 0; i < sig_.size(); ++i) {
      const EngSignal& s = sig_[i];
      if (s.group != static_cast<int>(g)) continue;
      const double pred = predicted_sd_m(static_cast<int>(i), p);
      if (s.phase) {
        res_phase[i] = s.phase_sd_m - pred - s.lambda_m * x_(s.state);
        rp.push_back(res_phase[i]);
      }
      if (s.code) {
        res_code[i] = s.code_sd_m - pred;
        rc.push_back(res_code[i]);
      }
    }
    const double med_p = rp.empty() ? 0.0 : mean_of_two_median(rp);
    const double med_c = rc.empty() ? 0.0 : mean_of_two_median(rc);
    for (size_t i = 0; i < sig_.size(); ++i) {
      EngSignal& s = sig_[i];
      if (s.group != static_cast<int>(g)) continue;
      if (s.phase && std::abs(res_phase[i] - med_p) > opt_.max_innovation_m) {
        s.phase = false;
        close_arc(s.state - kEngPos);
        s.state = -1;
        count("innovation_rejected");
      }
      if (s.code && std::abs(res_code[i] - med_c) > opt_.max_innovation_m) {
        s.code = false;
        count("code_innovation_rejected");
      }
    }
  }
}

void RtkFilter::Impl::choose_references() {
  for (size_t g = 0; g < groups_.size(); ++g) {
    EngGroup& gr = groups_[g];
    // Phase: highest elevation, preferring signals whose arc may be fixed (no half-cycle flag)
    // and that have code.
    double best = -1e9, best_c = -1e9;
    for (size_t i = 0; i < sig_.size(); ++i) {
      const EngSignal& s = sig_[i];
      if (s.group != static_cast<int>(g)) continue;
      if (s.phase) {
        const bool half = arcs_[s.state - kEngPos].half_cycle;
        // Satellites before pseudolites (a PL's elevation says little about its quality).
        const double score = s.elevation_rad - (half ? 10.0 : 0.0) - (s.code ? 0.0 : 5.0) -
                             (s.sat->pseudolite ? 2.0 : 0.0);
        if (score > best) {
          best = score;
          gr.ref_phase = static_cast<int>(i);
        }
      }
      if (s.code && s.elevation_rad > best_c) {
        best_c = s.elevation_rad;
        gr.ref_code = static_cast<int>(i);
      }
    }
    // The code reference is the phase reference when that has code (one reference per group).
    if (gr.ref_phase >= 0 && sig_[gr.ref_phase].code) gr.ref_code = gr.ref_phase;
    if (gr.ref_phase >= 0) {
      const int key = sig_[gr.ref_phase].key;
      auto it = last_ref_.find(gr.sys_key);
      if (it != last_ref_.end() && it->second != key) count("reference_changes");
      last_ref_[gr.sys_key] = key;
    }
  }
}

int RtkFilter::Impl::float_update() {
  // Rows: per group, the code DDs (signal − reference) then the phase DDs (the code first
  // brings the position to decimetres before the precise phase rows: better conditioned).
  struct Row {
    int k, r;
    bool phase;
  };
  std::vector<Row> rows;
  rows.reserve(2 * sig_.size());
  for (size_t g = 0; g < groups_.size(); ++g) {
    const EngGroup& gr = groups_[g];
    for (int pass = 0; pass < 2; ++pass) {
      const int ref = pass == 1 ? gr.ref_phase : gr.ref_code;
      if (ref < 0) continue;
      for (size_t i = 0; i < sig_.size(); ++i) {
        const EngSignal& s = sig_[i];
        if (s.group != static_cast<int>(g) || static_cast<int>(i) == ref) continue;
        if (pass == 1 ? s.phase : s.code) rows.push_back(Row{static_cast<int>(i), ref, pass == 1});
      }
    }
  }
  const int m = static_cast<int>(rows.size());
  int n_phase = 0;
  for (const Row& r : rows)
    n_phase += r.phase ? 1 : 0;
  if (m == 0) return 0;

  // Columns: the position and the ambiguity states the phase rows touch.
  cols_.assign({0, 1, 2});
  std::vector<int> col_of_state(x_.size(), -1);
  for (int c = 0; c < kEngPos; ++c)
    col_of_state[c] = c;
  for (const Row& r : rows) {
    if (!r.phase) continue;
    for (int idx : {sig_[r.k].state, sig_[r.r].state}) {
      if (col_of_state[idx] < 0) {
        col_of_state[idx] = static_cast<int>(cols_.size());
        cols_.push_back(idx);
      }
    }
  }
  const int nc = static_cast<int>(cols_.size());

  // Blocks of rows sharing a reference and a type (contiguous by construction): the DD
  // covariance of a block is diag(σ²_SD,k) + σ²_SD,ref·11ᵀ; blocks are independent.
  std::vector<int> block;
  for (int a = 0; a < m; ++a) {
    if (a == 0 || rows[a].r != rows[a - 1].r || rows[a].phase != rows[a - 1].phase) {
      block.push_back(a);
    }
  }
  block.push_back(m);

  // The states in use: up to the highest live arc slot (free slots are reused lowest first,
  // so this is about the live count; a free slot inside has zero rows and columns).
  int n = kEngPos;
  for (size_t i = 0; i < arcs_.size(); ++i) {
    if (arcs_[i].key >= 0) n = kEngPos + static_cast<int>(i) + 1;
  }
  auto P = P_.topLeftCorner(n, n);
  const Eigen::VectorXd x_prior = x_.head(n);
  const Eigen::MatrixXd P_prior = P;
  Eigen::VectorXd xi = x_prior;
  Eigen::VectorXd z(m), h(m), delta(n);
  Eigen::MatrixXd hb, pc, pht, sb, kb;
  std::vector<int> bcols;
  Eigen::Vector3d dk, dr;
  for (int it = 0; it < kEngMaxIterations; ++it) {
    H_.setZero(m, nc);
    const Eigen::Vector3d p = xi.head<3>();
    double min_range_m = 1e30;
    for (int a = 0; a < m; ++a) {
      const Row& r = rows[a];
      const EngSignal& sk = sig_[r.k];
      const EngSignal& sr = sig_[r.r];
      const double pk = predicted_sd_m(r.k, p, &dk);
      const double pr = predicted_sd_m(r.r, p, &dr);
      min_range_m = std::min({min_range_m, (sk.sat->tx_rover_ecef_m - p).norm(),
                              (sr.sat->tx_rover_ecef_m - p).norm()});
      H_.block<1, 3>(a, 0) = (dk - dr).transpose();
      h(a) = pk - pr;
      if (r.phase) {
        z(a) = sk.phase_sd_m - sr.phase_sd_m;
        h(a) += sk.lambda_m * xi(sk.state) - sr.lambda_m * xi(sr.state);
        H_(a, col_of_state[sk.state]) += sk.lambda_m;
        H_(a, col_of_state[sr.state]) -= sr.lambda_m;
      } else {
        z(a) = sk.code_sd_m - sr.code_sd_m;
      }
    }
    // Iterated EKF: the innovation about the prior, linearised at the current iterate.
    v_ = z - h;
    for (int c = 0; c < nc; ++c)
      v_ -= H_.col(c) * (x_prior(cols_[c]) - xi(cols_[c]));
    // Whitening per block (R_b = L Lᵀ; rows L⁻¹H, L⁻¹v have unit, independent noise), then
    // one scalar update per row: O(n²) each instead of the m×m innovation covariance.
    for (size_t b = 0; b + 1 < block.size(); ++b) {
      const int a0 = block[b], nb = block[b + 1] - block[b];
      const EngSignal& sr = sig_[rows[a0].r];
      const bool phase = rows[a0].phase;
      R_.setConstant(nb, nb, phase ? sr.var_phase_update_m2 : sr.var_code_sd_m2);
      for (int a = 0; a < nb; ++a) {
        const EngSignal& sk = sig_[rows[a0 + a].k];
        R_(a, a) += phase ? sk.var_phase_update_m2 : sk.var_code_sd_m2;
      }
      const Eigen::LLT<Eigen::MatrixXd> llt(R_);
      if (llt.info() != Eigen::Success) {
        count("update_singular");
        return 0;
      }
      llt.matrixL().solveInPlace(H_.middleRows(a0, nb));
      llt.matrixL().solveInPlace(v_.segment(a0, nb));
    }
    if (it > 0) P = P_prior;
    delta.setZero();
    // One Kalman update per whitened block (blocks are independent after whitening): a
    // rank-nb update of P over the block's own columns (position + its group's ambiguities).
    for (size_t b = 0; b + 1 < block.size(); ++b) {
      const int a0 = block[b], nb = block[b + 1] - block[b];
      bcols.clear();
      for (int c = 0; c < nc; ++c) {
        if (!H_.block(a0, c, nb, 1).isZero(0.0)) bcols.push_back(c);
      }
      const int ncb = static_cast<int>(bcols.size());
      hb.resize(nb, ncb);
      pc.resize(n, ncb);
      Eigen::VectorXd r = v_.segment(a0, nb);
      for (int q = 0; q < ncb; ++q) {
        const int st = cols_[bcols[q]];
        hb.col(q) = H_.block(a0, bcols[q], nb, 1);
        pc.col(q) = P.col(st);
        r -= hb.col(q) * delta(st);
      }
      pht.noalias() = pc * hb.transpose();  // n × nb
      sb = Eigen::MatrixXd::Identity(nb, nb);
      for (int q = 0; q < ncb; ++q)
        sb.noalias() += hb.col(q) * pht.row(cols_[bcols[q]]);
      const Eigen::LLT<Eigen::MatrixXd> llt(sb);
      if (llt.info() != Eigen::Success) {
        count("update_singular");
        continue;
      }
      // K = PHᵀ S⁻¹ (n × nb); δ += K r; P −= K (PHᵀ)ᵀ.
      kb = llt.solve(pht.transpose()).transpose();
      delta.noalias() += kb * r;
      P.noalias() -= kb * pht.transpose();
    }
    const Eigen::VectorXd x_new = x_prior + delta;
    const double step_m = (x_new.head<3>() - xi.head<3>()).norm();
    xi = x_new;
    // Relinearise only while the range's curvature over the step, step²/(2ρ), exceeds the
    // tolerance: never for satellites (ρ = 2e7 m), a few times for a near pseudolite.
    if (step_m * step_m / (2.0 * min_range_m) < kEngIterationTol_m) break;
  }
  x_.head(n) = xi;
  P = 0.5 * (P + P.transpose()).eval();
  return n_phase;
}

}  // namespace plnav::rtk
