// Thin particles (core/thin_support.h, theory eqs. 6a-6c): a support that spans one direction
// (a bar, 2D and 3D) or two (a membrane, 3D) gives the pseudo-inverse L, F exact along the
// spanned directions for any affine motion, and the completed F carries the stress of a bar
// (uniaxial) or a membrane (plane stress): none across the missing directions, the Young's
// modulus of the reduced law along the kept ones, objective under rotation.
#include "bond_cloud.h"
#include "corrected_sph.h"
#include "elastic.h"
#include "kernel.h"
#include "material.h"
#include "test_rock.h"
#include "thin_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using gpd::ElasticConstants;
using gpd::Kernel;
using gpd::KernelType;
using gpd::Mat;
using gpd::Mat3;
using gpd::PlaneMode;
using gpd::Vec;
using gpd::Vec3;

namespace {

constexpr double kDx = 1e-3;

using gpd_test::rock;

// particles on a line through the origin along a (7 of them), or on the plane spanned by a1,
// a2 (7 x 7), spacing dx
template <int D> std::vector<Vec<D>> line(const Vec<D> &a)
{
  std::vector<Vec<D>> X;
  for (int k = -3; k <= 3; k++) X.push_back(k * kDx * a);
  return X;
}

std::vector<Vec3> plane(const Vec3 &a1, const Vec3 &a2)
{
  std::vector<Vec3> X;
  for (int p = -3; p <= 3; p++)
    for (int q = -3; q <= 3; q++) X.push_back(p * kDx * a1 + q * kDx * a2);
  return X;
}

// L and F of particle i of the cloud under the motion x = A X + b, F completed (eqs. 6a-6c)
template <int D>
int thin_state(const std::vector<Vec<D>> &X, int i, const Mat<D> &A, const ElasticConstants &c, Mat<D> &L, Mat<D> &F)
{
  const Kernel W(KernelType::CubicSpline, D, 1.5 * kDx);
  const std::vector<double> V(X.size(), std::pow(kDx, D));
  gpd_test::BondCloud<D> cloud(X, V, W);
  const gpd::BondTable t = cloud.table();
  const Mat<D> M = gpd::shape_matrix<D>(t, cloud.g.data(), i);
  Mat<D> Lfull;
  EXPECT_FALSE(gpd::correction_from_shape<D>(M, Lfull)) << "the support spans every direction";
  const int r = gpd::thin_correction_from_shape<D>(M, L);
  const std::vector<double> x = cloud.mapped(A, Vec<D>::Constant(0.3 * kDx));
  F = gpd::particle_deformation_gradient<D>(t, cloud.g.data(), x.data(), i, L);
  F = gpd::complete_thin_gradient<D>(F, L, c.lambda, c.mu);
  return r;
}

template <int D> Mat<D> second_piola(const Mat<D> &F, const ElasticConstants &c)
{
  const Mat<D> E = 0.5 * (F.transpose() * F - Mat<D>::Identity());
  Mat<D> S;
  double w = 0.0, s33 = 0.0;
  gpd::svk_second_piola<D>(E, c, 1.0, S, w, s33);
  return S;
}

Mat<2> rotation2(double t)
{
  Mat<2> R;
  R << std::cos(t), -std::sin(t), std::sin(t), std::cos(t);
  return R;
}

Mat3 rotation3(const Vec3 &axis, double t)
{
  return Eigen::AngleAxisd(t, axis.normalized()).toRotationMatrix();
}

}    // namespace

TEST(ThinSupport, FullSupportIsNotThin)
{
  const Kernel W(KernelType::CubicSpline, 2, 1.5 * kDx);
  std::vector<Vec<2>> X;
  for (int p = -3; p <= 3; p++)
    for (int q = -3; q <= 3; q++) X.push_back(Vec<2>(p * kDx, q * kDx));
  gpd_test::BondCloud<2> cloud(X, std::vector<double>(X.size(), kDx * kDx), W);
  const Mat<2> M = gpd::shape_matrix<2>(cloud.table(), cloud.g.data(), 24);
  Mat<2> L;
  EXPECT_EQ(gpd::thin_correction_from_shape<2>(M, L), 1) << "at most D - 1 directions are kept";
  EXPECT_EQ(gpd::thin_correction_from_shape<2>(Mat<2>::Zero(), L), 0);
  EXPECT_EQ(L.cwiseAbs().maxCoeff(), 0.0);
}

// A bar in plane strain along a direction 30 deg off the axes: L M projects on it; F maps it
// as A does, whatever A does across it; the stress is uniaxial with E / (1 - nu^2).
TEST(ThinSupport, BarInPlaneStrainCarriesUniaxialStress)
{
  const gpd::Material m = rock(69e9, 0.26);
  const ElasticConstants c = gpd::elastic_constants(m, 2, PlaneMode::Strain);
  const Vec<2> a(std::cos(0.5236), std::sin(0.5236));
  const auto X = line<2>(a);
  for (const int i : {0, 1, 3}) {    // an end, next to it, the middle
    Mat<2> A;
    A << 1.0012, 0.37, -0.21, 0.93;    // stretch along a and any motion across it
    A = rotation2(0.7) * A;
    Mat<2> L, F;
    ASSERT_EQ(thin_state<2>(X, i, A, c, L, F), 1) << "particle " << i;
    EXPECT_LT((F * a - A * a).norm(), 1e-13) << "F along the bar as the motion";
    EXPECT_GT(F.determinant(), 0.0);
    const Mat<2> S = second_piola<2>(F, c);
    const Vec<2> b(-a[1], a[0]);
    const double Eaa = 0.5 * ((A * a).squaredNorm() - 1.0);
    const double Ebar = m.youngs / (1.0 - m.poisson * m.poisson);
    EXPECT_NEAR(a.dot(S * a), Ebar * Eaa, 1e-12 * Ebar) << "uniaxial modulus E/(1-nu^2)";
    EXPECT_NEAR(b.dot(S * b), 0.0, 1e-12 * Ebar) << "no stress across the bar";
    EXPECT_NEAR(a.dot(S * b), 0.0, 1e-12 * Ebar) << "no shear";
  }
}

TEST(ThinSupport, BarInPlaneStressHasYoungsModulus)
{
  const gpd::Material m = rock(50e9, 0.3);
  const ElasticConstants c = gpd::elastic_constants(m, 2, PlaneMode::Stress);
  const Vec<2> a(0.0, 1.0);
  Mat<2> A;
  A << 1.0, 0.0, 0.05, 0.998;
  Mat<2> L, F;
  ASSERT_EQ(thin_state<2>(line<2>(a), 2, A, c, L, F), 1);
  const Mat<2> S = second_piola<2>(F, c);
  const double Eaa = 0.5 * ((A * a).squaredNorm() - 1.0);
  EXPECT_NEAR(S(1, 1), m.youngs * Eaa, 1e-12 * m.youngs);
  EXPECT_NEAR(S(0, 0), 0.0, 1e-12 * m.youngs);
}

TEST(ThinSupport, BarIn3DHasYoungsModulusAndIsObjective)
{
  const gpd::Material m = rock(69e9, 0.26);
  const ElasticConstants c = gpd::elastic_constants(m, 3, PlaneMode::Strain);
  const Vec3 a = Vec3(1.0, 2.0, -0.5).normalized();
  const auto X = line<3>(a);
  Mat3 A = Mat3::Identity() + 1e-3 * a * a.transpose();
  A(2, 0) += 0.2;    // anything across the bar
  Mat3 L, F;
  ASSERT_EQ(thin_state<3>(X, 3, A, c, L, F), 1);
  EXPECT_LT((F * a - A * a).norm(), 1e-13);
  const Mat3 S = second_piola<3>(F, c);
  const double Eaa = 0.5 * ((A * a).squaredNorm() - 1.0);
  EXPECT_NEAR(a.dot(S * a), m.youngs * Eaa, 1e-12 * m.youngs);
  EXPECT_NEAR((S - a.dot(S * a) * a * a.transpose()).cwiseAbs().maxCoeff(), 0.0, 1e-12 * m.youngs);
  // the same motion followed by a rotation: the same second Piola-Kirchhoff stress
  for (const double t : {0.3, 2.0, 3.14159}) {
    Mat3 L2, F2;
    thin_state<3>(X, 3, Mat3(rotation3(Vec3(0.2, -1.0, 0.4), t) * A), c, L2, F2);
    EXPECT_LT((second_piola<3>(F2, c) - S).cwiseAbs().maxCoeff(), 1e-12 * m.youngs) << "rotation " << t;
  }
}

TEST(ThinSupport, MembraneIn3DCarriesPlaneStress)
{
  const gpd::Material m = rock(69e9, 0.26);
  const ElasticConstants c = gpd::elastic_constants(m, 3, PlaneMode::Strain);
  const Vec3 a1 = Vec3(1.0, 1.0, 0.0).normalized(), a2 = Vec3(0.0, 0.3, 1.0).cross(a1).normalized();
  const Vec3 n = a1.cross(a2);
  const auto X = plane(a1, a2);
  Mat3 A = Mat3::Identity() + 1e-3 * a1 * a1.transpose() - 4e-4 * a2 * a2.transpose() + 2e-4 * a1 * a2.transpose();
  A += 0.1 * n * a1.transpose() + 0.3 * Vec3(0.2, 0.1, -1.0) * n.transpose();    // out-of-plane parts
  A = rotation3(Vec3(1.0, -0.2, 0.5), 0.9) * A;
  for (const int i : {0, 10, 24}) {    // a corner, inside an edge, the middle
    Mat3 L, F;
    ASSERT_EQ(thin_state<3>(X, i, A, c, L, F), 2) << "particle " << i;
    EXPECT_LT((F * a1 - A * a1).norm(), 1e-13);
    EXPECT_LT((F * a2 - A * a2).norm(), 1e-13);
    const Mat3 S = second_piola<3>(F, c);
    const Mat3 C = A.transpose() * A;
    Mat<2> E2;
    E2 << a1.dot(C * a1) - 1.0, a1.dot(C * a2), a2.dot(C * a1), a2.dot(C * a2) - 1.0;
    E2 *= 0.5;
    const double mu = m.shear_modulus(), lam = m.lame_lambda();
    const double lam_ps = 2.0 * lam * mu / (lam + 2.0 * mu);
    const Mat<2> S2 = lam_ps * E2.trace() * Mat<2>::Identity() + 2.0 * mu * E2;
    EXPECT_NEAR(a1.dot(S * a1), S2(0, 0), 1e-12 * m.youngs);
    EXPECT_NEAR(a1.dot(S * a2), S2(0, 1), 1e-12 * m.youngs);
    EXPECT_NEAR(a2.dot(S * a2), S2(1, 1), 1e-12 * m.youngs);
    EXPECT_NEAR((S * n).norm(), 0.0, 1e-12 * m.youngs) << "no traction on the membrane's faces";
  }
}
