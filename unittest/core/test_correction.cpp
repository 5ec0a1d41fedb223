// Corrected-gradient / deformation-gradient tests: the linear patch test on lattice
// blocks (every particle, including corners, edges and faces), on irregular clouds with
// broken bonds, and the free-fragment detection. The patch tests run the passes of
// corrected_sph.h over a bond table, as pair gpd/bond does.
#include "bond_cloud.h"
#include "corrected_sph.h"
#include "kernel.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

using gpd::Kernel;
using gpd::KernelType;
using gpd::Mat;
using gpd::Vec;

namespace {

template <int D> std::vector<Vec<D>> lattice(int n, double dx)
{
  std::vector<Vec<D>> X;
  int total = 1;
  for (int a = 0; a < D; ++a) total *= n;
  for (int k = 0; k < total; ++k) {
    Vec<D> p;
    int rest = k;
    for (int a = 0; a < D; ++a) {
      p[a] = (rest % n) * dx;
      rest /= n;
    }
    X.push_back(p);
  }
  return X;
}

template <int D> double rel_max_abs(const Mat<D> &F, const Mat<D> &A)
{
  return (F - A).cwiseAbs().maxCoeff() / A.cwiseAbs().maxCoeff();
}

template <int D> Mat<D> rotation(double angle)
{
  Mat<D> R = Mat<D>::Identity();
  const double c = std::cos(angle), s = std::sin(angle);
  R(0, 0) = c;
  R(0, 1) = -s;
  R(1, 0) = s;
  R(1, 1) = c;
  if (D == 3) {
    // compose with a rotation about x so that the 3D rotation is not planar
    Mat<D> Rx = Mat<D>::Identity();
    Rx(1, 1) = std::cos(0.4);
    Rx(1, 2) = -std::sin(0.4);
    Rx(2, 1) = std::sin(0.4);
    Rx(2, 2) = std::cos(0.4);
    R = Rx * R;
  }
  return R;
}

template <int D> std::vector<Mat<D>> affine_maps(std::mt19937 &rng)
{
  std::vector<Mat<D>> maps;
  Mat<D> stretch = Mat<D>::Identity();
  stretch(0, 0) = 1.3;
  stretch(1, 1) = 0.8;
  if (D == 3) stretch(D - 1, D - 1) = 1.1;
  maps.push_back(stretch);
  Mat<D> shear = Mat<D>::Identity();
  shear(0, 1) = 0.45;
  maps.push_back(shear);
  maps.push_back(rotation<D>(0.7));
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  for (int k = 0; k < 3; ++k) {
    Mat<D> A;
    for (int a = 0; a < D; ++a)
      for (int b = 0; b < D; ++b) A(a, b) = (a == b ? 1.0 : 0.0) + u(rng);
    // well conditioned: reject if the condition number is large
    Eigen::JacobiSVD<Mat<D>> svd(A);
    const auto sv = svd.singularValues();
    if (sv(D - 1) < 0.2 * sv(0) || A.determinant() <= 0.0) {
      --k;
      continue;
    }
    maps.push_back(A);
  }
  return maps;
}

// For every particle: M, L, then F for each affine map, with the pair's passes over the bond
// table; F must equal A. Bonds are all pairs with |X_ij| < 2h; omega(i, j) = 0 breaks one.
template <int D, class Omega>
void patch_test(const std::vector<Vec<D>> &X, const std::vector<double> &V, const Kernel &W,
                Omega omega, std::mt19937 &rng, const std::string &name, double tol = 1e-10)
{
  const std::vector<Mat<D>> maps = affine_maps<D>(rng);
  Vec<D> b;
  for (int a = 0; a < D; ++a) b[a] = 0.37 * (a + 1) - 1.1;
  const gpd_test::BondCloud<D> cloud(X, V, W, [&](int i, int j) { return omega(i, j) == 0.0; });
  const gpd::BondTable t = cloud.table();
  const int n = static_cast<int>(X.size());
  int checked = 0;
  for (int i = 0; i < n; ++i) {
    const Mat<D> M = gpd::shape_matrix<D>(t, cloud.g.data(), i);
    Mat<D> L;
    ASSERT_TRUE(gpd::correction_from_shape<D>(M, L)) << name << " particle " << i;
    // L is the inverse of M
    EXPECT_LT((L * M - Mat<D>::Identity()).cwiseAbs().maxCoeff(), 1e-12) << name << " particle " << i;
    for (const Mat<D> &A : maps) {
      const std::vector<double> x = cloud.mapped(A, b);
      const Mat<D> F = gpd::particle_deformation_gradient<D>(t, cloud.g.data(), x.data(), i, L);
      EXPECT_LT(rel_max_abs<D>(F, A), tol) << name << " particle " << i << "\nF =\n"
                                          << F << "\nA =\n" << A;
      ++checked;
    }
  }
  EXPECT_EQ(checked, n * static_cast<int>(maps.size()));
}

}    // namespace

TEST(Correction, PatchTest2DSquareLatticeEveryParticle)
{
  std::mt19937 rng(7);
  const double dx = 0.01;
  const std::vector<Vec<2>> X = lattice<2>(8, dx);
  const std::vector<double> V(X.size(), dx * dx);
  for (KernelType t : {KernelType::CubicSpline, KernelType::WendlandC2})
    for (double hf : {1.5, 1.2, 2.0}) {
      const Kernel W(t, 2, hf * dx);
      patch_test<2>(X, V, W, [](int, int) { return 1.0; }, rng,
                    std::string("2D ") + gpd::kernel_name(t) + " h/dx=" + std::to_string(hf));
    }
}

TEST(Correction, PatchTest3DCubicLatticeEveryParticle)
{
  std::mt19937 rng(8);
  const double dx = 0.02;
  const std::vector<Vec<3>> X = lattice<3>(5, dx);
  const std::vector<double> V(X.size(), dx * dx * dx);
  for (KernelType t : {KernelType::CubicSpline, KernelType::WendlandC2}) {
    const Kernel W(t, 3, 1.5 * dx);
    patch_test<3>(X, V, W, [](int, int) { return 1.0; }, rng,
                  std::string("3D ") + gpd::kernel_name(t));
  }
}

// Consistency does not depend on a regular lattice, equal volumes or intact bonds: an
// irregular cloud with random volumes and a crack (bonds crossing x = x_c, y < y_c,
// broken with omega = 0) must still give F = A exactly for every particle.
TEST(Correction, PatchTestIrregularCloudWithCrack)
{
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-0.25, 0.25), uv(0.6, 1.4);
  const double dx = 1.0;
  {
    std::vector<Vec<2>> X = lattice<2>(9, dx);
    std::vector<double> V(X.size());
    for (size_t k = 0; k < X.size(); ++k) {
      X[k] += Vec<2>(u(rng), u(rng)) * dx;
      V[k] = uv(rng) * dx * dx;
    }
    const double xc = 4.1 * dx, yc = 4.0 * dx;
    auto omega = [&](int i, int j) {
      const bool cross = (X[i][0] - xc) * (X[j][0] - xc) < 0.0;
      const bool low = X[i][1] < yc && X[j][1] < yc;
      return (cross && low) ? 0.0 : 1.0;
    };
    patch_test<2>(X, V, Kernel(KernelType::WendlandC2, 2, 1.6 * dx), omega, rng, "2D irregular crack");
  }
  {
    std::vector<Vec<3>> X = lattice<3>(5, dx);
    std::vector<double> V(X.size());
    for (size_t k = 0; k < X.size(); ++k) {
      X[k] += Vec<3>(u(rng), u(rng), u(rng)) * dx;
      V[k] = uv(rng) * dx * dx * dx;
    }
    auto omega = [&](int i, int j) { return (X[i][2] - 2.1) * (X[j][2] - 2.1) < 0.0 && X[i][0] < 2.0 ? 0.0 : 1.0; };
    patch_test<3>(X, V, Kernel(KernelType::CubicSpline, 3, 1.5 * dx), omega, rng, "3D irregular crack");
  }
}

// The corrected gradient reproduces a linear field: sum_j omega (X_ij)(x) L g_ij = I.
TEST(Correction, CorrectedGradientReproducesIdentity)
{
  const double dx = 1.0;
  const std::vector<Vec<2>> X = lattice<2>(6, dx);
  const Kernel W(KernelType::CubicSpline, 2, 1.3 * dx);
  for (size_t i = 0; i < X.size(); ++i) {
    Mat<2> M = Mat<2>::Zero();
    for (size_t j = 0; j < X.size(); ++j) {
      if (j == i || (X[j] - X[i]).norm() >= W.support()) continue;
      gpd::add_to_shape_matrix<2>(M, 1.0, Vec<2>(dx * dx * W.gradient<2>(Vec<2>(X[j] - X[i]))), Vec<2>(X[j] - X[i]));
    }
    Mat<2> L;
    ASSERT_TRUE(gpd::correction_from_shape<2>(M, L));
    Mat<2> S = Mat<2>::Zero();
    for (size_t j = 0; j < X.size(); ++j) {
      if (j == i || (X[j] - X[i]).norm() >= W.support()) continue;
      const Vec<2> Xij = X[j] - X[i];
      const Vec<2> gc = L * (dx * dx * W.gradient<2>(Xij));
      S += Xij * gc.transpose();
    }
    EXPECT_LT((S - Mat<2>::Identity()).cwiseAbs().maxCoeff(), 1e-12) << "particle " << i;
  }
}

TEST(Correction, ShapeMatrixAccumulatesOuterProduct)
{
  Mat<3> M = Mat<3>::Zero();
  const Vec<3> g(1.0, -2.0, 0.5), X(0.3, 0.7, -1.1);
  gpd::add_to_shape_matrix<3>(M, 0.5, g, X);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) EXPECT_DOUBLE_EQ(M(a, b), 0.5 * g[a] * X[b]);
  Mat<3> G = Mat<3>::Zero();
  const Vec<3> x(2.0, 0.1, -0.4);
  gpd::add_to_deformation_sum<3>(G, 0.25, x, g);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) EXPECT_DOUBLE_EQ(G(a, b), 0.25 * x[a] * g[b]);
}

TEST(Correction, SingleBondIsFragment)
{
  const Kernel W(KernelType::CubicSpline, 2, 1.0);
  const Vec<2> X(0.8, 0.3);
  Mat<2> M = Mat<2>::Zero();
  gpd::add_to_shape_matrix<2>(M, 1.0, Vec<2>(W.gradient<2>(X)), X);
  Mat<2> L = Mat<2>::Constant(7.0);
  EXPECT_FALSE(gpd::correction_from_shape<2>(M, L));
  EXPECT_TRUE(L.isZero(0.0));

  const Kernel W3(KernelType::WendlandC2, 3, 1.0);
  const Vec<3> X3(0.8, 0.3, -0.5);
  Mat<3> M3 = Mat<3>::Zero();
  gpd::add_to_shape_matrix<3>(M3, 1.0, Vec<3>(W3.gradient<3>(X3)), X3);
  Mat<3> L3 = Mat<3>::Constant(7.0);
  EXPECT_FALSE(gpd::correction_from_shape<3>(M3, L3));
  EXPECT_TRUE(L3.isZero(0.0));
}

TEST(Correction, CollinearBondsAreFragment)
{
  const Kernel W(KernelType::CubicSpline, 2, 1.0);
  const Vec<2> dir = Vec<2>(0.6, 0.8);
  Mat<2> M = Mat<2>::Zero();
  for (double s : {-1.7, -0.9, 0.4, 1.1, 1.9}) {
    const Vec<2> X = s * dir;
    gpd::add_to_shape_matrix<2>(M, 1.0, Vec<2>(W.gradient<2>(X)), X);
  }
  Mat<2> L = Mat<2>::Constant(7.0);
  EXPECT_FALSE(gpd::correction_from_shape<2>(M, L));
  EXPECT_TRUE(L.isZero(0.0));

  // 3D: collinear, and also coplanar bonds (rank 2) are fragments
  const Kernel W3(KernelType::CubicSpline, 3, 1.0);
  const Vec<3> d3 = Vec<3>(1.0, 2.0, -2.0) / 3.0;
  Mat<3> M3 = Mat<3>::Zero();
  for (double s : {-1.5, 0.5, 1.2}) {
    const Vec<3> X = s * d3;
    gpd::add_to_shape_matrix<3>(M3, 1.0, Vec<3>(W3.gradient<3>(X)), X);
  }
  Mat<3> L3;
  EXPECT_FALSE(gpd::correction_from_shape<3>(M3, L3));
  EXPECT_TRUE(L3.isZero(0.0));

  Mat<3> P3 = Mat<3>::Zero();
  for (const Vec<3> &X : {Vec<3>(1, 0, 0), Vec<3>(0, 1, 0), Vec<3>(-1, 0, 0), Vec<3>(0.7, -0.7, 0)})
    gpd::add_to_shape_matrix<3>(P3, 1.0, Vec<3>(W3.gradient<3>(X)), X);
  EXPECT_FALSE(gpd::correction_from_shape<3>(P3, L3));
  EXPECT_TRUE(L3.isZero(0.0));

  // no bonds at all
  Mat<2> Z = Mat<2>::Zero();
  EXPECT_FALSE(gpd::correction_from_shape<2>(Z, L));
  EXPECT_TRUE(L.isZero(0.0));

  // two non-collinear bonds span the plane: not a fragment, and L = M^-1
  Mat<2> M2 = Mat<2>::Zero();
  for (const Vec<2> &X : {Vec<2>(1.0, 0.0), Vec<2>(0.0, 1.0)})
    gpd::add_to_shape_matrix<2>(M2, 1.0, Vec<2>(W.gradient<2>(X)), X);
  EXPECT_TRUE(gpd::correction_from_shape<2>(M2, L));
  EXPECT_LT((L * M2 - Mat<2>::Identity()).cwiseAbs().maxCoeff(), 1e-14);
}

// A particle that damage broke bonds of needs d + 2 intact bonds for a deformation gradient of
// its own, however well its few bonds span the space (decisions page, "Fewest bonds d + 2").
template <int D> void check_minimum_support(const std::vector<Vec<D>> &bonds)
{
  const Kernel W(KernelType::CubicSpline, D, 1.0);
  Mat<D> M = Mat<D>::Zero();
  for (size_t n = 0; n < bonds.size(); n++) {
    gpd::add_to_shape_matrix<D>(M, 1.0, Vec<D>(W.gradient<D>(bonds[n])), bonds[n]);
    const int count = (int) n + 1;
    Mat<D> L = Mat<D>::Constant(7.0), Lshape;
    const bool spans = gpd::correction_from_shape<D>(M, Lshape);
    const bool own = gpd::correction_from_support<D>(count, true, M, L);    // damaged
    if (count < D) EXPECT_FALSE(spans) << count;
    EXPECT_EQ(own, count >= D + 2 && spans) << count;
    if (own)
      EXPECT_LT((L * M - Mat<D>::Identity()).cwiseAbs().maxCoeff(), 1e-13) << count;
    else
      EXPECT_TRUE(L.isZero(0.0)) << count;
    // an undamaged particle: only the shape matrix decides (its support is the body's shape)
    Mat<D> Lu;
    EXPECT_EQ(gpd::correction_from_support<D>(count, false, M, Lu), spans) << count;
  }
}

TEST(Correction, FewerThanDPlusTwoBondsAreNoSupport)
{
  // 2D: from the second bond on the shape matrix is well conditioned, but only 4 bonds support
  check_minimum_support<2>({Vec<2>(1.0, 0.0), Vec<2>(0.0, 1.0), Vec<2>(0.7, 0.7), Vec<2>(-1.0, 0.2)});
  const Kernel W(KernelType::CubicSpline, 2, 1.0);
  Mat<2> M = Mat<2>::Zero();
  for (const Vec<2> &X : {Vec<2>(1.0, 0.0), Vec<2>(0.0, 1.0), Vec<2>(0.7, 0.7)})
    gpd::add_to_shape_matrix<2>(M, 1.0, Vec<2>(W.gradient<2>(X)), X);
  Mat<2> L;
  EXPECT_TRUE(gpd::correction_from_shape<2>(M, L));       // three bonds span the plane well
  EXPECT_FALSE(gpd::correction_from_support<2>(3, true, M, L));  // but no support of a damaged particle
  // 3D: 5 bonds
  check_minimum_support<3>({Vec<3>(1.0, 0.0, 0.0), Vec<3>(0.0, 1.0, 0.0), Vec<3>(0.0, 0.0, 1.0),
                            Vec<3>(-0.6, 0.5, 0.4), Vec<3>(0.3, -0.8, 0.5), Vec<3>(0.5, 0.5, -0.6)});
}

TEST(Correction, StressBondForceFormula)
{
  Mat<2> Ai, Aj;
  Ai << 1.0, 2.0, -0.5, 3.0;
  Aj << -1.5, 0.25, 4.0, 0.5;
  const Vec<2> g(0.3, -0.7);
  const Vec<2> f = gpd::stress_bond_force<2>(0.5, 2.0, Ai, Aj, g);
  // by hand: 0.5 * 2 * (Ai + Aj) g, Ai + Aj = [[-0.5, 2.25], [3.5, 3.5]]
  EXPECT_NEAR(f[0], -0.5 * 0.3 + 2.25 * -0.7, 1e-15);
  EXPECT_NEAR(f[1], 3.5 * 0.3 + 3.5 * -0.7, 1e-15);
  EXPECT_TRUE(gpd::stress_bond_force<2>(0.0, 2.0, Ai, Aj, g).isZero(0.0));
}

// f_ij and f_ji are exact negatives for arbitrary A_i, A_j, V_i, V_j, X.
template <int D> void force_antisymmetry(std::mt19937 &rng)
{
  std::uniform_real_distribution<double> u(-1.0, 1.0), uv(0.2, 3.0);
  for (KernelType t : {KernelType::CubicSpline, KernelType::WendlandC2}) {
    const Kernel W(t, D, 0.7);
    for (int k = 0; k < 200; ++k) {
      Mat<D> Ai, Aj;
      for (int a = 0; a < D; ++a)
        for (int b = 0; b < D; ++b) {
          Ai(a, b) = 1e9 * u(rng);
          Aj(a, b) = 1e9 * u(rng);
        }
      const double Vi = uv(rng), Vj = uv(rng), omega = 0.5 + 0.5 * std::fabs(u(rng));
      Vec<D> X;
      for (int a = 0; a < D; ++a) X[a] = 0.8 * u(rng);
      if (X.norm() >= W.support() || X.norm() < 1e-3) continue;
      const Vec<D> gij = Vj * W.gradient<D>(X);
      const Vec<D> gji = Vi * W.gradient<D>(Vec<D>(-X));
      const Vec<D> fij = gpd::stress_bond_force<D>(omega, Vi, Ai, Aj, gij);
      const Vec<D> fji = gpd::stress_bond_force<D>(omega, Vj, Aj, Ai, gji);
      // Relative to the size of the terms that are summed, omega V_i |A_i + A_j| |g_ij|:
      // (A_i + A_j) g may cancel to far below that, and then only round-off of the terms
      // is left, which is not an antisymmetry defect.
      const double scale = omega * Vi * (Ai + Aj).norm() * gij.norm();
      EXPECT_LE((fij + fji).norm(), 1e-14 * scale) << "D = " << D;
      EXPECT_GT(fij.norm(), 0.0);
    }
  }
}

TEST(Correction, StressBondForceAntisymmetric)
{
  std::mt19937 rng(21);
  force_antisymmetry<2>(rng);
  force_antisymmetry<3>(rng);
}
