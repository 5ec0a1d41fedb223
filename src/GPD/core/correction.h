// Corrected kernel gradient and total-Lagrangian deformation gradient (doc/theory.rst,
// eqs. 4-6). Per bond i->j the pair keeps g_ij = V_j grad W(X_ij), X_ij = X_j - X_i.
//   shape matrix   M_i = sum_j w_ij g_ij (x) X_ij          L_i = M_i^-1        (eq. 4)
//   corrected grad      L_i g_ij                                               (eq. 5)
//   F_i = sum_j w_ij x_ij (x) L_i g_ij = (sum_j w_ij x_ij (x) g_ij) L_i^T      (eq. 6)
// With L = M^-1, F is exact for any affine motion, whatever the support (surfaces,
// cracks): that is the consistency the patch test checks.
#ifndef GPD_CORE_CORRECTION_H
#define GPD_CORE_CORRECTION_H

#include "types.h"

namespace gpd {

// Smallest ratio of singular values of M for which L = M^-1 is accepted. Below it the
// particle's intact bonds no longer span the space: it is a free fragment (theory §2.4).
constexpr double kFragmentConditionLimit = 2.0e-1;

template <int D> inline void add_to_shape_matrix(Mat<D> &M, double omega, const Vec<D> &g, const Vec<D> &X)
{
  M.noalias() += omega * g * X.transpose();
}

// L = M^-1 when M is well conditioned; otherwise L = 0 and false (free fragment).
template <int D> inline bool correction_from_shape(const Mat<D> &M, Mat<D> &L)
{
  Eigen::JacobiSVD<Mat<D>> svd(M);
  const auto sv = svd.singularValues();
  const double smax = sv(0), smin = sv(D - 1);
  if (!(smax > 0.0) || !(smin > kFragmentConditionLimit * smax)) {
    L.setZero();
    return false;
  }
  L = M.inverse();
  return true;
}

template <int D> inline void add_to_deformation_sum(Mat<D> &G, double omega, const Vec<D> &x, const Vec<D> &g)
{
  G.noalias() += omega * x * g.transpose();
}

// F = G L^T with G = sum_j w_ij x_ij (x) g_ij.
template <int D> inline Mat<D> deformation_gradient(const Mat<D> &G, const Mat<D> &L)
{
  return G * L.transpose();
}

// Force on i from bond i-j through the particles' stress-like tensors A = P L (eq. 11):
//   f_ij = w_ij V_i (A_i + A_j) g_ij,   pairwise antisymmetric since g_ji = -(V_i/V_j) g_ij.
template <int D>
inline Vec<D> stress_bond_force(double omega, double Vi, const Mat<D> &Ai, const Mat<D> &Aj, const Vec<D> &g)
{
  return omega * Vi * ((Ai + Aj) * g);
}

}    // namespace gpd

#endif
