// Corrected SPH over virtual bonds (doc/theory.rst, eqs. 3-6, 11-13): the per-bond primitives
// and the per-particle passes of one force evaluation, written over the bond table
// (bond_table.h), so the package and the unit tests run the same assembly.
// Per bond i->j the pair keeps g_ij = V_j grad W(X_ij), X_ij = X_j - X_i.
//   shape matrix   M_i = sum_j w_ij g_ij (x) X_ij          L_i = M_i^-1        (eq. 4)
//   corrected grad      L_i g_ij                                               (eq. 5)
//   F_i = sum_j w_ij x_ij (x) L_i g_ij = (sum_j w_ij x_ij (x) g_ij) L_i^T      (eq. 6)
// With L = M^-1, F is exact for any affine motion, whatever the support (surfaces,
// cracks): that is the consistency the patch test checks.
#ifndef GPD_CORE_CORRECTED_SPH_H
#define GPD_CORE_CORRECTED_SPH_H

#include "bond_table.h"
#include "hourglass.h"
#include "kernel.h"
#include "types.h"

namespace gpd {

// Smallest ratio of singular values of M for which L = M^-1 is accepted. Below it the
// particle's intact bonds no longer span the space: it is a free fragment (theory §2.4).
constexpr double kFragmentConditionLimit = 2.0e-1;

// Fewest intact bonds that give a particle that damage broke bonds of a deformation gradient
// of its own (theory §2.4): D + 2. With D + 1 or fewer partners F_i is the deformation of one
// simplex of damaged neighbours, with at most D redundant equations, and the break that
// leaves it so can put the neighbourhood's non-affine motion into it as strain (a disc
// particle of test_impact.py from 5e-3 J to 26 J at once, 4 bonds to 3; decisions page).
template <int D> constexpr int kMinimumSupportBonds = D + 2;

// D x D block stored row-major at a (per-particle arrays of the pair: F, A, L).
template <int D> inline Mat<D> load_block(const double *a)
{
  return Eigen::Map<const Eigen::Matrix<double, D, D, Eigen::RowMajor>>(a);
}

template <int D> inline void store_block(const Mat<D> &m, double *a)
{
  Eigen::Map<Eigen::Matrix<double, D, D, Eigen::RowMajor>> out(a);
  out = m;
}

// L is kept as a full 3x3 row-major block; 2D uses its upper-left corner.
template <int D> inline Mat<D> load_correction(const double *a)
{
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(a).topLeftCorner<D, D>();
}

template <int D> inline void store_correction(const Mat<D> &L, double *a)
{
  Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> full(a);
  full.setZero();
  full.topLeftCorner<D, D>() = L;
}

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

// L = M^-1 for a well conditioned M and, if damage broke bonds of the particle, at least
// kMinimumSupportBonds<D> intact ones; otherwise L = 0 and false (free fragment, or thin if
// damage broke none). The count applies to damaged particles only: an undamaged support is
// the body's shape (flaws, surfaces, other types), which the thin test judges.
template <int D> inline bool correction_from_support(int intact_bonds, bool damaged, const Mat<D> &M, Mat<D> &L)
{
  if (damaged && intact_bonds < kMinimumSupportBonds<D>) {
    L.setZero();
    return false;
  }
  return correction_from_shape<D>(M, L);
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

// ---------------------------------------------------------------------------------------
// Per-particle passes over the bond table. x: positions (local and ghost, 3 per particle);
// g: D values per slot (g_ij); fields F, A: one row of `stride` doubles per particle with
// the D x D block row-major at its start.
// ---------------------------------------------------------------------------------------

template <int D> inline Vec<D> bond_vector(const double *x, int i, int j)
{
  return Eigen::Map<const Vec<D>>(x + 3 * (std::size_t) j) - Eigen::Map<const Vec<D>>(x + 3 * (std::size_t) i);
}

template <int D> inline Vec<D> bond_g(const double *g, std::size_t slot)
{
  return Eigen::Map<const Vec<D>>(g + D * slot);
}

// g_ij = V_j grad W(X_ij) = w_ij X_ij with w_ij = V_j W'(r) / r, r = |X_ij| (eq. 3 and
// §2.3); the bond rows of the pair keep w_ij alone (core/bond_loops.h), with the same bits.
inline double kernel_gradient_weight(const Kernel &W, double Vj, double r)
{
  return Vj * W.derivative(r) / r;
}
template <int D> inline void kernel_gradient_weighted(const Kernel &W, double Vj, const double *X, double r, double *g)
{
  const double w = kernel_gradient_weight(W, Vj, r);
  for (int d = 0; d < D; d++) g[d] = w * X[d];
}

// M_i of eq. 4 over the active (intact, partner known) bonds.
template <int D> inline Mat<D> shape_matrix(const BondTable &t, const double *g, int i)
{
  Mat<D> M = Mat<D>::Zero();
  for (int k = 0; k < t.bonds(i); k++) {
    if (!t.active(i, k)) continue;
    const std::size_t s = t.slot(i, k);
    add_to_shape_matrix<D>(M, 1.0, bond_g<D>(g, s), t.X_vec<D>(i, k));
  }
  return M;
}

// F_i of eq. 6.
template <int D> inline Mat<D> particle_deformation_gradient(const BondTable &t, const double *g, const double *x, int i,
                                                              const Mat<D> &L)
{
  Mat<D> G = Mat<D>::Zero();
  for (int k = 0; k < t.bonds(i); k++) {
    if (!t.active(i, k)) continue;
    const std::size_t s = t.slot(i, k);
    add_to_deformation_sum<D>(G, 1.0, bond_vector<D>(x, i, t.partner_of(i, k)), bond_g<D>(g, s));
  }
  return deformation_gradient<D>(G, L);
}

// Surface vector s_i = L_i sum_j g_ij over the active bonds: zero for a complete symmetric
// support, pointing into the body at a surface (how F_i responds to moving particle i alone,
// dF_i = -dx_i (x) s_i).
template <int D> inline Vec<D> surface_vector(const BondTable &t, const double *g, int i, const Mat<D> &L)
{
  Vec<D> s = Vec<D>::Zero();
  for (int k = 0; k < t.bonds(i); k++)
    if (t.active(i, k)) s += bond_g<D>(g, t.slot(i, k));
  return L * s;
}

// Hourglass sums of particle i (eqs. 12-13) over its active bonds whose partner is not a
// fragment: Q = sum k e (x) X (P_hg,i = -Q / (2 V_i)), the direct bond forces k e and the
// particle's share of the energy (each bond is seen from both ends). k: one value per slot.
// visit(j, x_ij, f_ij) is called for each bond force (virial).
template <int D> struct HourglassSums {
  Mat<D> Q = Mat<D>::Zero();
  Vec<D> force = Vec<D>::Zero();
  double energy = 0.0;
};

template <int D, class Visit>
inline HourglassSums<D> hourglass_sums(const BondTable &t, const double *k_hg, const double *x, const double *F,
                                       int stride, const int *fragment, int i, const Mat<D> &Fi, Visit visit)
{
  HourglassSums<D> h;
  for (int k = 0; k < t.bonds(i); k++) {
    const std::size_t s = t.slot(i, k);
    if (!t.active(i, k) || k_hg[s] == 0.0) continue;
    const int j = t.partner[s];
    if (fragment[j]) continue;
    const Vec<D> X = t.X_vec<D>(i, k);
    const Vec<D> xij = bond_vector<D>(x, i, j);
    const Vec<D> e = hourglass_error<D>(xij, X, Fi, load_block<D>(F + (std::size_t) stride * j));
    const double kw = k_hg[s];
    h.Q.noalias() += kw * e * X.transpose();
    h.energy += 0.25 * kw * e.squaredNorm();
    const Vec<D> fij = kw * e;
    h.force += fij;
    visit(j, xij, fij);
  }
  return h;
}

// Bond forces on particle i (eq. 11): sum_j V_i (A_i + A_j) g_ij over the active bonds, plus
// extra(j, s, x_ij) for each bond (the artificial viscosity, eq. 16); visit(j, x_ij, f_ij).
template <int D, class Extra, class Visit>
inline Vec<D> particle_bond_forces(const BondTable &t, const double *g, const double *x, const double *A, int stride,
                                   int i, double Vi, Extra extra, Visit visit)
{
  const Mat<D> Ai = load_block<D>(A + (std::size_t) stride * i);
  Vec<D> fi = Vec<D>::Zero();
  for (int k = 0; k < t.bonds(i); k++) {
    if (!t.active(i, k)) continue;
    const std::size_t s = t.slot(i, k);
    const int j = t.partner[s];
    const Vec<D> gij = bond_g<D>(g, s);
    const Vec<D> xij = bond_vector<D>(x, i, j);
    Vec<D> fij = stress_bond_force<D>(1.0, Vi, Ai, load_block<D>(A + (std::size_t) stride * j), gij);
    extra(j, gij, xij, fij);
    fi += fij;
    visit(j, xij, fij);
  }
  return fi;
}

}    // namespace gpd

#endif
