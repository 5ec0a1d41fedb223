// Thin particles (doc/theory.rst §2.4, eqs. 6a-6c): a particle whose intact bonds span fewer
// directions than the dimension although damage broke none of them. Flaws and free surfaces
// leave such supports where they meet at a shallow angle (the tip of the sliver between a joint
// and a side of the specimen) and in strips one particle wide. Such a particle is rock: it
// carries the stress of a bar (its bonds span one direction) or of a membrane (two, in 3D),
// where a free fragment, its state once damage has taken its bonds, carries none.
//   L = sum over the kept directions a of a a^T / s_a                              (eq. 6a)
// the pseudo-inverse of M over its eigen-directions with |s_a| > kFragmentConditionLimit
// |s|max (the others are those the bonds do not span; keeping them made L ill-conditioned,
// decisions.rst "Fragment limit 0.2"). F = G L^T then maps each kept direction a as an affine
// motion does and every other direction to zero; it is completed by a stretch and the
// rotation of the kept part that leave no stress across the missing directions (eq. 6b):
// uniaxial stress for a bar, plane stress for a membrane. For St Venant-Kirchhoff the
// condensation is exact in the Green strain: with E_aa the strain along the kept directions,
//   bar, 2D:       E_bb = -lambda E_aa / (lambda + 2 mu)      (lambda of the plane mode)
//   bar, 3D:       E_bb = E_cc = -lambda E_aa / (2 (lambda + mu))
//   membrane, 3D:  E_cc = -lambda (E_11 + E_22) / (lambda + 2 mu)                  (eq. 6c)
// and no shear with the missing directions, so S has components along the kept directions
// only and P L (eq. 11) is the exact gradient of the energy of F: the forces are conservative.
#ifndef GPD_CORE_THIN_SUPPORT_H
#define GPD_CORE_THIN_SUPPORT_H

#include "corrected_sph.h"
#include "types.h"

#include <algorithm>
#include <cmath>

namespace gpd {

// Eigen-directions of the symmetric M (or L) with |eigenvalue| above `ratio` times the largest,
// as the first r columns of `basis` (orthonormal); returns r (0 for M = 0).
template <int D> inline int kept_directions(const Mat<D> &M, double ratio, Mat<D> &basis, Vec<D> &values)
{
  const Mat<D> S = 0.5 * (M + M.transpose());
  Eigen::SelfAdjointEigenSolver<Mat<D>> es(S);
  const Vec<D> ev = es.eigenvalues();
  const Mat<D> vec = es.eigenvectors();
  const double smax = ev.cwiseAbs().maxCoeff();
  basis.setZero();
  values.setZero();
  if (!(smax > 0.0)) return 0;
  int r = 0;
  for (int k = D - 1; k >= 0; k--) {    // |ev| need not be sorted: take them in turn
    if (std::abs(ev[k]) > ratio * smax) {
      basis.col(r) = vec.col(k);
      values[r] = ev[k];
      r++;
    }
  }
  return r;
}

// Eq. 6a: L for a thin particle (one that correction_from_shape() refused); returns the number
// of kept directions, at most D - 1, or 0 with L = 0 when the bonds span nothing (M = 0).
template <int D> inline int thin_correction_from_shape(const Mat<D> &M, Mat<D> &L)
{
  Mat<D> basis;
  Vec<D> values;
  int r = kept_directions<D>(M, kFragmentConditionLimit, basis, values);
  L.setZero();
  if (r == D) {
    // correction_from_shape()'s singular-value test refused M, this test keeps every direction:
    // M is at the limit to round-off; drop its weakest direction
    int weakest = 0;
    for (int k = 1; k < D; k++)
      if (std::abs(values[k]) < std::abs(values[weakest])) weakest = k;
    basis.col(weakest) = basis.col(D - 1);
    values[weakest] = values[D - 1];
    r = D - 1;
  }
  for (int k = 0; k < r; k++) L.noalias() += basis.col(k) * basis.col(k).transpose() / values[k];
  return r;
}

// The rotation that turns the unit vector a into the unit vector b by the smallest angle.
inline Mat3 rotation_between(const Vec3 &a, const Vec3 &b)
{
  const Vec3 v = a.cross(b);
  const double c = a.dot(b);
  Mat3 K;
  K << 0.0, -v[2], v[1], v[2], 0.0, -v[0], -v[1], v[0], 0.0;
  if (c > -1.0 + 1e-12) return Mat3::Identity() + K + K * K / (1.0 + c);
  // opposite: half a turn about any axis normal to a
  Vec3 axis = a.cross(Vec3::UnitX());
  if (axis.norm() < 1e-6) axis = a.cross(Vec3::UnitY());
  axis.normalize();
  return 2.0 * axis * axis.transpose() - Mat3::Identity();
}

inline double stretch_of_green_strain(double E)
{
  return std::sqrt(std::max(1.0 + 2.0 * E, 1e-12));
}

// Eq. 6b-6c: F of a thin particle, completed. F: G L^T with the pseudo-inverse L of eq. 6a;
// lambda, mu: the Lame constants of the in-plane law (ElasticConstants::lambda, mu).
template <int D> inline Mat<D> complete_thin_gradient(const Mat<D> &F, const Mat<D> &L, double lambda, double mu)
{
  Mat<D> basis;
  Vec<D> values;
  const int r = kept_directions<D>(L, 1e-6, basis, values);
  if (r == 0 || r == D) return F;
  if constexpr (D == 2) {
    const Vec<2> a = basis.col(0), b(-a[1], a[0]);
    const Vec<2> u = F * a;
    const double len = u.norm();
    if (!(len > 0.0)) return F;
    const double Eaa = 0.5 * (u.squaredNorm() - 1.0);
    const double sb = stretch_of_green_strain(-lambda * Eaa / (lambda + 2.0 * mu));
    const Vec<2> ub = u / len, bb(-ub[1], ub[0]);
    return u * a.transpose() + sb * bb * b.transpose();
  } else {
    if (r == 1) {
      const Vec3 a = basis.col(0);
      const Vec3 u = F * a;
      const double len = u.norm();
      if (!(len > 0.0)) return F;
      const double Eaa = 0.5 * (u.squaredNorm() - 1.0);
      const double sl = stretch_of_green_strain(-lambda * Eaa / (2.0 * (lambda + mu)));
      const Mat3 R = rotation_between(a, u / len);
      return u * a.transpose() + sl * R * (Mat3::Identity() - a * a.transpose());
    }
    const Vec3 a1 = basis.col(0), a2 = basis.col(1), c = a1.cross(a2);
    const Vec3 u1 = F * a1, u2 = F * a2;
    const Vec3 n = u1.cross(u2);
    const double area = n.norm();
    if (!(area > 0.0)) return F;
    const double tr = 0.5 * (u1.squaredNorm() - 1.0) + 0.5 * (u2.squaredNorm() - 1.0);
    const double sc = stretch_of_green_strain(-lambda * tr / (lambda + 2.0 * mu));
    return u1 * a1.transpose() + u2 * a2.transpose() + sc * (n / area) * c.transpose();
  }
}

}    // namespace gpd

#endif
