#pragma once
/// @file sym4.hpp
/// Small kernels on SampleState (a symmetric 4x4 normal matrix or its inverse): adding one
/// geometry row by a Sherman-Morrison update, and the DOP quantities of Q. Header-only so the
/// evaluator's inner loop inlines them.

#include <cmath>

#include <Eigen/Dense>

#include "plnav/plan/geometry.hpp"

namespace plnav::plan {

inline Eigen::Matrix4d to_matrix(const SampleState& s) {
  Eigen::Matrix4d M;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      M(r, c) = s.m[sym_index(r, c)];
  return M;
}

/// The state of a normal matrix N from n rows: Q = N^-1 when n >= 4 and N is regular by the
/// criterion of dop_from_geometry() (lambda_min >= 1e-12 lambda_max), else N itself.
inline SampleState state_from_normal(const Eigen::Matrix4d& N, int n) {
  SampleState s;
  s.n_signals = static_cast<uint8_t>(n > 255 ? 255 : n);
  const Eigen::Matrix4d* M = &N;
  Eigen::Matrix4d Q;
  if (n >= 4) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> es(N, Eigen::EigenvaluesOnly);
    const double lmax = es.eigenvalues().maxCoeff(), lmin = es.eigenvalues().minCoeff();
    if (lmax > 0.0 && lmin >= 1e-12 * lmax) {
      Q = N.ldlt().solve(Eigen::Matrix4d::Identity());
      M = &Q;
      s.solvable = 1;
    }
  }
  for (int r = 0; r < 4; ++r)
    for (int c = r; c < 4; ++c)
      s.m[sym_index(r, c)] = (*M)(r, c);
  return s;
}

/// Traces of Q: position block, its up-up element (up^T Q_pos up) and the whole matrix.
struct QTraces {
  double pos = 0.0, up = 0.0, all = 0.0;
};

inline double up_quadratic(const double* q, const Eigen::Vector3d& u) {
  return u[0] * u[0] * q[0] + u[1] * u[1] * q[4] + u[2] * u[2] * q[7] +
         2.0 * (u[0] * u[1] * q[1] + u[0] * u[2] * q[2] + u[1] * u[2] * q[5]);
}

inline QTraces traces(const SampleState& s, const Eigen::Vector3d& up) {
  const double* q = s.m;
  QTraces t;
  t.pos = q[0] + q[4] + q[7];
  t.up = up_quadratic(q, up);
  t.all = t.pos + q[9];
  return t;
}

/// a = Q g for the symmetric Q in q.
inline void sym_times(const double* q, const double* g, double* a) {
  a[0] = q[0] * g[0] + q[1] * g[1] + q[2] * g[2] + q[3] * g[3];
  a[1] = q[1] * g[0] + q[4] * g[1] + q[5] * g[2] + q[6] * g[3];
  a[2] = q[2] * g[0] + q[5] * g[1] + q[7] * g[2] + q[8] * g[3];
  a[3] = q[3] * g[0] + q[6] * g[1] + q[8] * g[2] + q[9] * g[3];
}

/// Adds the row g with weight w to s in place (Sherman-Morrison on Q, or N += w g g^T).
inline void add_row(SampleState& s, const double* g, double w) {
  if (s.solvable) {
    double a[4];
    sym_times(s.m, g, a);
    const double inv = 1.0 / (1.0 / w + g[0] * a[0] + g[1] * a[1] + g[2] * a[2] + g[3] * a[3]);
    for (int r = 0; r < 4; ++r)
      for (int c = r; c < 4; ++c)
        s.m[sym_index(r, c)] -= a[r] * a[c] * inv;
    if (s.n_signals < 255) ++s.n_signals;
    return;
  }
  Eigen::Matrix4d N = to_matrix(s);
  const Eigen::Map<const Eigen::Vector4d> gv(g);
  N.noalias() += w * gv * gv.transpose();
  s = state_from_normal(N, s.n_signals + 1);
}

/// Traces of Q after adding row g (weight w) to s, without changing s. False when the result
/// is not solvable.
inline bool traces_after_row(const SampleState& s, const double* g, double w,
                             const Eigen::Vector3d& up, QTraces& t) {
  if (s.solvable) {
    double a[4];
    sym_times(s.m, g, a);
    const double inv = 1.0 / (1.0 / w + g[0] * a[0] + g[1] * a[1] + g[2] * a[2] + g[3] * a[3]);
    const double* q = s.m;
    const double pos2 = a[0] * a[0] + a[1] * a[1] + a[2] * a[2];
    const double ua = up[0] * a[0] + up[1] * a[1] + up[2] * a[2];
    t.pos = q[0] + q[4] + q[7] - pos2 * inv;
    t.up = up_quadratic(q, up) - ua * ua * inv;
    t.all = t.pos + q[9] - a[3] * a[3] * inv;
    return true;
  }
  if (s.n_signals + 1 < 4) return false;
  SampleState c = s;
  add_row(c, g, w);
  if (!c.solvable) return false;
  t = traces(c, up);
  return true;
}

}  // namespace plnav::plan
