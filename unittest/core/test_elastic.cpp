// St Venant-Kirchhoff law: zero state, Hooke limit, P = dW/dF, objectivity, plane
// strain / plane stress reductions, elastic constants and wave speed, time step.
// Compressible neo-Hookean (eqs. 10d-10f): agreement with SVK to O(strain^2), P = dW/dF,
// objectivity, the plane modes as the embedded 3D law, monotone uniaxial compression to 50 %.
#include "elastic.h"
#include "material.h"
#include "solid_model.h"
#include "test_rock.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using gpd::ElasticConstants;
using gpd::Mat;
using gpd::Mat3;
using gpd::Material;
using gpd::PlaneMode;

namespace {

using gpd_test::rock;

// hand formulas
double lam(double E, double nu) { return E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu)); }
double shear(double E, double nu) { return E / (2.0 * (1.0 + nu)); }

template <int D> Mat<D> random_near_identity(std::mt19937 &rng, double amp)
{
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Mat<D> F;
  for (int a = 0; a < D; ++a)
    for (int b = 0; b < D; ++b) F(a, b) = (a == b ? 1.0 : 0.0) + amp * u(rng);
  return F;
}

Mat3 rotation3(double a, double b, double c)
{
  return (Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(b, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(c, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// dW/dF by central differences of step h
template <int D, class Energy> Mat<D> energy_gradient_fd(const Energy &W, const Mat<D> &F, double h)
{
  Mat<D> G;
  for (int a = 0; a < D; ++a)
    for (int b = 0; b < D; ++b) {
      Mat<D> Fp = F, Fm = F;
      Fp(a, b) += h;
      Fm(a, b) -= h;
      G(a, b) = (W(Fp) - W(Fm)) / (2.0 * h);
    }
  return G;
}

template <int D> double energy(const Mat<D> &F, const ElasticConstants &c)
{
  Mat<D> P;
  double w;
  gpd::svk_piola<D>(F, c, P, w);
  return w;
}

template <int D> Mat<D> piola(const Mat<D> &F, const ElasticConstants &c)
{
  Mat<D> P;
  double w;
  gpd::svk_piola<D>(F, c, P, w);
  return P;
}

}    // namespace

TEST(Elastic, ConstantsMatchHandFormulas)
{
  for (double nu : {0.0, 0.2, 0.25, 0.3, 0.45, -0.3}) {
    const double E = 30e9, rho = 2500.0;
    const Material m = rock(E, nu, rho);
    const double l = lam(E, nu), mu = shear(E, nu);
    for (int dim : {2, 3}) {
      const ElasticConstants c = gpd::elastic_constants(m, dim, PlaneMode::Strain);
      EXPECT_NEAR(c.lambda, l, 1e-12 * E);
      EXPECT_NEAR(c.lambda3d, l, 1e-12 * E);
      EXPECT_NEAR(c.mu, mu, 1e-12 * E);
      EXPECT_EQ(c.mode, PlaneMode::Strain);
      // P wave: sqrt((lambda + 2 mu) / rho) = sqrt(E (1 - nu) / ((1 + nu)(1 - 2 nu) rho))
      const double cp = std::sqrt(E * (1.0 - nu) / ((1.0 + nu) * (1.0 - 2.0 * nu) * rho));
      EXPECT_NEAR(gpd::p_wave_speed(m, dim, PlaneMode::Strain), cp, 1e-12 * cp);
    }
    const ElasticConstants cs = gpd::elastic_constants(m, 2, PlaneMode::Stress);
    // plane stress: lambda* = E nu / (1 - nu^2), lambda* + 2 mu = E / (1 - nu^2)
    EXPECT_NEAR(cs.lambda, E * nu / (1.0 - nu * nu), 1e-12 * E);
    EXPECT_NEAR(cs.lambda3d, l, 1e-12 * E);
    EXPECT_NEAR(cs.mu, mu, 1e-12 * E);
    EXPECT_EQ(cs.mode, PlaneMode::Stress);
    const double cps = std::sqrt(E / ((1.0 - nu * nu) * rho));
    EXPECT_NEAR(gpd::p_wave_speed(m, 2, PlaneMode::Stress), cps, 1e-12 * cps);
    // the 3D law ignores the plane mode
    const ElasticConstants c3s = gpd::elastic_constants(m, 3, PlaneMode::Stress);
    EXPECT_NEAR(c3s.lambda, l, 1e-12 * E);
  }
  // a concrete hand value: E = 50 GPa, nu = 0.25, rho = 2650 -> lambda = mu = 20 GPa,
  // c_p = sqrt(60e9 / 2650) = 4758.31... m/s
  const Material m = rock();
  EXPECT_NEAR(gpd::p_wave_speed(m, 3, PlaneMode::Strain), 4758.3098, 1e-3);
}

TEST(Elastic, ZeroStressAndEnergyAtIdentity)
{
  const Material m = rock();
  {
    const ElasticConstants c = gpd::elastic_constants(m, 3, PlaneMode::Strain);
    Mat3 P;
    double w = -1.0;
    gpd::svk_piola<3>(Mat3::Identity(), c, P, w);
    EXPECT_EQ(w, 0.0);
    EXPECT_TRUE(P.isZero(0.0));
    EXPECT_TRUE(gpd::svk_cauchy<3>(Mat3::Identity(), c).isZero(0.0));
  }
  for (PlaneMode mode : {PlaneMode::Strain, PlaneMode::Stress}) {
    const ElasticConstants c = gpd::elastic_constants(m, 2, mode);
    Mat<2> P;
    double w = -1.0;
    gpd::svk_piola<2>(Mat<2>::Identity(), c, P, w);
    EXPECT_EQ(w, 0.0);
    EXPECT_TRUE(P.isZero(0.0));
    EXPECT_TRUE(gpd::svk_cauchy<2>(Mat<2>::Identity(), c).isZero(0.0));
  }
}

// Rigid rotations carry no stress or energy (finite-strain law).
TEST(Elastic, RigidRotationIsStressFree)
{
  const Material m = rock();
  const ElasticConstants c = gpd::elastic_constants(m, 3, PlaneMode::Strain);
  const Mat3 R = rotation3(0.7, -1.1, 2.3);
  EXPECT_LT(std::fabs(energy<3>(R, c)), 1e-15 * m.youngs);
  EXPECT_LT(gpd::svk_cauchy<3>(R, c).cwiseAbs().maxCoeff(), 1e-14 * m.youngs);
}

TEST(Elastic, UniaxialStrainHooke3D)
{
  const Material m = rock(40e9, 0.3);
  const ElasticConstants c = gpd::elastic_constants(m, 3, PlaneMode::Strain);
  const double l = lam(m.youngs, m.poisson), mu = shear(m.youngs, m.poisson);
  const double eps = 1e-7;
  for (int axis = 0; axis < 3; ++axis)
    for (double s : {1.0, -1.0}) {
      Mat3 F = Mat3::Identity();
      F(axis, axis) += s * eps;
      const Mat3 sigma = gpd::svk_cauchy<3>(F, c);
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) {
          if (a != b) {
            EXPECT_LT(std::fabs(sigma(a, b)), 1e-5 * l * eps);
            continue;
          }
          const double expect = (a == axis ? l + 2.0 * mu : l) * s * eps;
          EXPECT_NEAR(sigma(a, b), expect, 1e-5 * std::fabs(expect)) << "axis " << axis << " a " << a;
        }
    }
  // simple shear: sigma_xy = mu gamma
  Mat3 F = Mat3::Identity();
  F(0, 1) = eps;
  EXPECT_NEAR(gpd::svk_cauchy<3>(F, c)(0, 1), mu * eps, 1e-5 * mu * eps);
  EXPECT_NEAR(gpd::svk_cauchy<3>(F, c)(1, 0), mu * eps, 1e-5 * mu * eps);
}

template <int D> void check_piola_is_energy_derivative(const ElasticConstants &c, std::mt19937 &rng, double E)
{
  for (int trial = 0; trial < 20; ++trial) {
    const Mat<D> F = random_near_identity<D>(rng, 0.05);
    const Mat<D> P = piola<D>(F, c);
    const double delta = 1e-6;
    for (int a = 0; a < D; ++a)
      for (int b = 0; b < D; ++b) {
        Mat<D> Fp = F, Fm = F;
        Fp(a, b) += delta;
        Fm(a, b) -= delta;
        const double fd = (energy<D>(Fp, c) - energy<D>(Fm, c)) / (2.0 * delta);
        EXPECT_NEAR(P(a, b), fd, 1e-6 * P.cwiseAbs().maxCoeff()) << "D " << D << " (" << a << "," << b << ")";
      }
    // also at a large deformation
    const Mat<D> G = random_near_identity<D>(rng, 0.4);
    const Mat<D> PG = piola<D>(G, c);
    for (int a = 0; a < D; ++a)
      for (int b = 0; b < D; ++b) {
        Mat<D> Fp = G, Fm = G;
        Fp(a, b) += delta;
        Fm(a, b) -= delta;
        const double fd = (energy<D>(Fp, c) - energy<D>(Fm, c)) / (2.0 * delta);
        EXPECT_NEAR(PG(a, b), fd, 1e-6 * PG.cwiseAbs().maxCoeff()) << "large D " << D;
      }
  }
  (void) E;
}

TEST(Elastic, PiolaIsDerivativeOfEnergy)
{
  std::mt19937 rng(31);
  // unit-scale constants keep the finite-difference round-off small relative to P
  Material m = rock(1.0, 0.27, 1.0);
  check_piola_is_energy_derivative<3>(gpd::elastic_constants(m, 3, PlaneMode::Strain), rng, m.youngs);
  check_piola_is_energy_derivative<2>(gpd::elastic_constants(m, 2, PlaneMode::Strain), rng, m.youngs);
  check_piola_is_energy_derivative<2>(gpd::elastic_constants(m, 2, PlaneMode::Stress), rng, m.youngs);
}

// The energy is the quadratic form lambda/2 tr(E)^2 + mu E:E of the Green strain.
TEST(Elastic, EnergyDensityHandValue)
{
  Material m = rock(10.0, 0.3, 1.0);
  const ElasticConstants c = gpd::elastic_constants(m, 3, PlaneMode::Strain);
  Mat3 F = Mat3::Identity();
  F(0, 0) = 1.1;    // E_xx = (1.21 - 1)/2 = 0.105
  const double Exx = 0.105;
  const double expect = 0.5 * lam(10.0, 0.3) * Exx * Exx + shear(10.0, 0.3) * Exx * Exx;
  EXPECT_NEAR(energy<3>(F, c), expect, 1e-14);
}

TEST(Elastic, FrameIndifference3D)
{
  std::mt19937 rng(41);
  const Material m = rock(1.0, 0.22, 1.0);
  const ElasticConstants c = gpd::elastic_constants(m, 3, PlaneMode::Strain);
  for (int trial = 0; trial < 20; ++trial) {
    const Mat3 F = random_near_identity<3>(rng, 0.3);
    const Mat3 R = rotation3(0.3 * trial, 1.0 - 0.1 * trial, 0.7);
    const Mat3 RF = R * F;
    EXPECT_NEAR(energy<3>(RF, c), energy<3>(F, c), 1e-13);
    const Mat3 s = gpd::svk_cauchy<3>(F, c);
    const Mat3 sr = gpd::svk_cauchy<3>(RF, c);
    EXPECT_LT((sr - R * s * R.transpose()).cwiseAbs().maxCoeff(), 1e-13 * s.cwiseAbs().maxCoeff());
    // Cauchy stress is symmetric
    EXPECT_LT((s - s.transpose()).cwiseAbs().maxCoeff(), 1e-14 * s.cwiseAbs().maxCoeff());
  }
}

TEST(Elastic, FrameIndifference2D)
{
  std::mt19937 rng(42);
  const Material m = rock(1.0, 0.22, 1.0);
  for (PlaneMode mode : {PlaneMode::Strain, PlaneMode::Stress}) {
    const ElasticConstants c = gpd::elastic_constants(m, 2, mode);
    for (int trial = 0; trial < 20; ++trial) {
      const Mat<2> F = random_near_identity<2>(rng, 0.3);
      const double th = 0.7 + 0.4 * trial;
      Mat<2> R;
      R << std::cos(th), -std::sin(th), std::sin(th), std::cos(th);
      Mat3 R3 = Mat3::Identity();
      R3.topLeftCorner<2, 2>() = R;
      const Mat<2> RF = R * F;
      EXPECT_NEAR(energy<2>(RF, c), energy<2>(F, c), 1e-13);
      const Mat3 s = gpd::svk_cauchy<2>(F, c);
      const Mat3 sr = gpd::svk_cauchy<2>(RF, c);
      EXPECT_LT((sr - R3 * s * R3.transpose()).cwiseAbs().maxCoeff(), 1e-13 * s.cwiseAbs().maxCoeff());
    }
  }
}

// Plane strain is the 3D law with F = diag-block(F2, 1): compare at finite strain.
TEST(Elastic, PlaneStrainEqualsEmbedded3D)
{
  std::mt19937 rng(51);
  const Material m = rock(1.0, 0.31, 1.0);
  const ElasticConstants c2 = gpd::elastic_constants(m, 2, PlaneMode::Strain);
  const ElasticConstants c3 = gpd::elastic_constants(m, 3, PlaneMode::Strain);
  for (int trial = 0; trial < 20; ++trial) {
    const Mat<2> F = random_near_identity<2>(rng, 0.3);
    Mat3 F3 = Mat3::Identity();
    F3.topLeftCorner<2, 2>() = F;
    const Mat3 s2 = gpd::svk_cauchy<2>(F, c2);
    const Mat3 s3 = gpd::svk_cauchy<3>(F3, c3);
    EXPECT_LT((s2 - s3).cwiseAbs().maxCoeff(), 1e-14 * s3.cwiseAbs().maxCoeff());
    EXPECT_NEAR(energy<2>(F, c2), energy<3>(F3, c3), 1e-14);
  }
}

// Plane stress is the 3D law with F33 chosen so that S33 = 0:
// S33 = lambda (trE2 + E33) + 2 mu E33 = 0  =>  E33 = -lambda trE2 / (lambda + 2 mu).
// The 2D energy is the 3D energy at that E33 (the minimum over E33).
TEST(Elastic, PlaneStressEqualsEmbedded3D)
{
  std::mt19937 rng(52);
  const Material m = rock(1.0, 0.31, 1.0);
  const double l = lam(1.0, 0.31), mu = shear(1.0, 0.31);
  const ElasticConstants c2 = gpd::elastic_constants(m, 2, PlaneMode::Stress);
  const ElasticConstants c3 = gpd::elastic_constants(m, 3, PlaneMode::Strain);
  for (int trial = 0; trial < 20; ++trial) {
    const Mat<2> F = random_near_identity<2>(rng, 0.2);
    const double trE2 = 0.5 * ((F.transpose() * F).trace() - 2.0);
    const double E33 = -l * trE2 / (l + 2.0 * mu);
    Mat3 F3 = Mat3::Identity();
    F3.topLeftCorner<2, 2>() = F;
    F3(2, 2) = std::sqrt(1.0 + 2.0 * E33);
    const Mat3 s2 = gpd::svk_cauchy<2>(F, c2);
    const Mat3 s3 = gpd::svk_cauchy<3>(F3, c3);
    EXPECT_LT(std::fabs(s3(2, 2)), 1e-14 * s3.cwiseAbs().maxCoeff());    // construction check
    EXPECT_EQ(s2(2, 2), 0.0);
    EXPECT_LT((s2 - s3).cwiseAbs().maxCoeff(), 1e-13 * s3.cwiseAbs().maxCoeff());
    EXPECT_NEAR(energy<2>(F, c2), energy<3>(F3, c3), 1e-14);
  }
}

TEST(Elastic, PlaneStrainSmallStrainSigmaZZ)
{
  std::mt19937 rng(61);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (double nu : {0.1, 0.25, 0.4}) {
    const Material m = rock(30e9, nu);
    const ElasticConstants c = gpd::elastic_constants(m, 2, PlaneMode::Strain);
    for (int trial = 0; trial < 10; ++trial) {
      const double eps = 1e-7;
      Mat<2> F = Mat<2>::Identity();
      F(0, 0) += eps * u(rng);
      F(1, 1) += eps * u(rng);
      F(0, 1) += eps * u(rng);
      F(1, 0) = F(0, 1);    // symmetric small strain, no rotation
      const Mat3 s = gpd::svk_cauchy<2>(F, c);
      const double expect = nu * (s(0, 0) + s(1, 1));
      EXPECT_NEAR(s(2, 2), expect, 1e-5 * s.cwiseAbs().maxCoeff()) << "nu " << nu;
      // and the in-plane Hooke law with the 3D Lame constants
      const double l = lam(30e9, nu), mu = shear(30e9, nu);
      const double exx = F(0, 0) - 1.0, eyy = F(1, 1) - 1.0, exy = F(0, 1);
      EXPECT_NEAR(s(0, 0), l * (exx + eyy) + 2.0 * mu * exx, 1e-5 * s.cwiseAbs().maxCoeff());
      EXPECT_NEAR(s(1, 1), l * (exx + eyy) + 2.0 * mu * eyy, 1e-5 * s.cwiseAbs().maxCoeff());
      EXPECT_NEAR(s(0, 1), 2.0 * mu * exy, 1e-5 * s.cwiseAbs().maxCoeff());
      EXPECT_EQ(s(0, 2), 0.0);
      EXPECT_EQ(s(1, 2), 0.0);
    }
  }
}

// Uniaxial stress (sigma_yy = 0) under plane stress: lateral strain eps_yy = -nu eps_xx,
// sigma_xx / eps_xx = E, sigma_zz = 0.
TEST(Elastic, PlaneStressUniaxialStressYoungsModulus)
{
  for (double nu : {0.0, 0.2, 0.3, 0.45}) {
    const double E = 20e9;
    const Material m = rock(E, nu);
    const ElasticConstants c = gpd::elastic_constants(m, 2, PlaneMode::Stress);
    for (double exx : {1e-7, -1e-7}) {
      Mat<2> F = Mat<2>::Identity();
      F(0, 0) += exx;
      F(1, 1) += -nu * exx;
      const Mat3 s = gpd::svk_cauchy<2>(F, c);
      EXPECT_NEAR(s(0, 0) / exx, E, 1e-5 * E) << "nu " << nu;
      EXPECT_LT(std::fabs(s(1, 1)), 1e-5 * std::fabs(s(0, 0))) << "nu " << nu;
      EXPECT_EQ(s(2, 2), 0.0);
    }
  }
}

// Uniaxial stress under plane strain: sigma_yy = 0 requires eps_yy = -nu/(1-nu) eps_xx,
// then sigma_xx / eps_xx = E / (1 - nu^2) and sigma_zz = nu sigma_xx.
TEST(Elastic, PlaneStrainUniaxialStressModulus)
{
  for (double nu : {0.0, 0.2, 0.3, 0.45}) {
    const double E = 20e9;
    const Material m = rock(E, nu);
    const ElasticConstants c = gpd::elastic_constants(m, 2, PlaneMode::Strain);
    for (double exx : {1e-7, -1e-7}) {
      Mat<2> F = Mat<2>::Identity();
      F(0, 0) += exx;
      F(1, 1) += -nu / (1.0 - nu) * exx;
      const Mat3 s = gpd::svk_cauchy<2>(F, c);
      const double Eps = E / (1.0 - nu * nu);
      EXPECT_NEAR(s(0, 0) / exx, Eps, 1e-5 * Eps) << "nu " << nu;
      EXPECT_LT(std::fabs(s(1, 1)), 1e-5 * std::fabs(s(0, 0))) << "nu " << nu;
      EXPECT_NEAR(s(2, 2), nu * s(0, 0), 1e-5 * std::fabs(s(0, 0))) << "nu " << nu;
    }
  }
}

// 3D uniaxial stress: eps_yy = eps_zz = -nu eps_xx gives sigma_xx = E eps_xx.
TEST(Elastic, UniaxialStress3DYoungsModulus)
{
  for (double nu : {0.0, 0.25, 0.4}) {
    const double E = 70e9;
    const ElasticConstants c = gpd::elastic_constants(rock(E, nu), 3, PlaneMode::Strain);
    const double exx = 1e-7;
    Mat3 F = Mat3::Identity();
    F(0, 0) += exx;
    F(1, 1) -= nu * exx;
    F(2, 2) -= nu * exx;
    const Mat3 s = gpd::svk_cauchy<3>(F, c);
    EXPECT_NEAR(s(0, 0) / exx, E, 1e-5 * E);
    EXPECT_LT(std::fabs(s(1, 1)), 1e-5 * s(0, 0));
    EXPECT_LT(std::fabs(s(2, 2)), 1e-5 * s(0, 0));
  }
}

// Cauchy stress from the Piola stress: sigma = P F^T / J, checked against a hand value
// for a pure finite stretch F = diag(a, 1, 1): E_xx = (a^2-1)/2, S_xx = (lambda+2mu) E_xx,
// S_yy = S_zz = lambda E_xx, sigma_xx = a^2 S_xx / a = a S_xx, sigma_yy = S_yy / a.
TEST(Elastic, CauchyFiniteStretchHandValue)
{
  const ElasticConstants c = gpd::elastic_constants(rock(1.0, 0.25, 1.0), 3, PlaneMode::Strain);
  const double a = 1.2, Exx = 0.5 * (a * a - 1.0);
  const double l = lam(1.0, 0.25), mu = shear(1.0, 0.25);
  Mat3 F = Mat3::Identity();
  F(0, 0) = a;
  const Mat3 s = gpd::svk_cauchy<3>(F, c);
  EXPECT_NEAR(s(0, 0), a * (l + 2.0 * mu) * Exx, 1e-14);
  EXPECT_NEAR(s(1, 1), l * Exx / a, 1e-14);
  EXPECT_NEAR(s(2, 2), l * Exx / a, 1e-14);
}

TEST(Elastic, VoigtRoundTrip)
{
  Mat3 s;
  s << 1.0, 4.0, 5.0, 4.0, 2.0, 6.0, 5.0, 6.0, 3.0;
  const gpd::Voigt6 v = gpd::to_voigt(s);
  EXPECT_EQ(v[0], 1.0);
  EXPECT_EQ(v[1], 2.0);
  EXPECT_EQ(v[2], 3.0);
  EXPECT_EQ(v[3], 4.0);    // xy
  EXPECT_EQ(v[4], 5.0);    // xz
  EXPECT_EQ(v[5], 6.0);    // yz
  EXPECT_TRUE(gpd::from_voigt(v) == s);
}

TEST(Timestep, StableTimeStepFormula)
{
  // eq. 15: dt = C h / (c_p sqrt(1 + c_hg / 4) + |v|max) with the largest c_p of the materials
  gpd::Material soft, stiff;
  soft.density = 2000.0;
  soft.youngs = 10e9;
  soft.poisson = 0.25;
  stiff = soft;
  stiff.youngs = 90e9;
  const double lam = 90e9 * 0.25 / (1.25 * 0.5), mu = 90e9 / 2.5;
  const double cp = std::sqrt((lam + 2.0 * mu) / 2000.0);
  gpd::SolidSettings s;
  s.h = 2e-3;
  s.dt_safety = 0.5;
  for (double chg : {0.0, 1.0, 4.0}) {
    s.c_hourglass = chg;
    const gpd::SolidModel model(s, 3, {soft, stiff}, {-1, 0, 1}, gpd::TypePairTable<int>(2, 1));
    EXPECT_NEAR(model.max_wave_speed(), cp, 1e-12 * cp);
    EXPECT_NEAR(model.stable_time_step(1000.0), 0.5 * 2e-3 / (cp * std::sqrt(1.0 + 0.25 * chg) + 1000.0), 1e-20);
  }
}

// ---- damaged law (eqs. 10a-10c) ----------------------------------------------------

namespace {

template <int D> double damaged_energy(const Mat<D> &F, const ElasticConstants &c, double g)
{
  Mat<D> P;
  double w;
  gpd::svk_piola<D>(F, c, P, w, g);
  return w;
}

template <int D> void check_damaged_piola_is_energy_gradient(const ElasticConstants &c, double g, double amp)
{
  std::mt19937 rng(31 + D);
  for (int trial = 0; trial < 20; ++trial) {
    const Mat<D> F = random_near_identity<D>(rng, amp);
    Mat<D> P;
    double w;
    gpd::svk_piola<D>(F, c, P, w, g);
    const Mat<D> num = energy_gradient_fd<D>([&](const Mat<D> &G) { return damaged_energy<D>(G, c, g); }, F, 1e-7);
    EXPECT_LT((P - num).cwiseAbs().maxCoeff(), 2e-6 * c.mu) << "D " << D << " g " << g;
  }
}

}    // namespace

TEST(DamagedLaw, UndamagedIsStVenantKirchhoff)
{
  std::mt19937 rng(5);
  for (PlaneMode mode : {PlaneMode::Strain, PlaneMode::Stress}) {
    const ElasticConstants c2 = gpd::elastic_constants(rock(), 2, mode);
    for (int t = 0; t < 20; ++t) {
      const Mat<2> F = random_near_identity<2>(rng, 0.05);
      const Mat<2> E = 0.5 * (F.transpose() * F - Mat<2>::Identity());
      Mat<2> P;
      double w;
      gpd::svk_piola<2>(F, c2, P, w, 1.0);
      const Mat<2> S = c2.lambda * E.trace() * Mat<2>::Identity() + 2.0 * c2.mu * E;
      EXPECT_LT((P - F * S).cwiseAbs().maxCoeff(), 1e-9 * c2.mu);
      EXPECT_NEAR(w, 0.5 * c2.lambda * E.trace() * E.trace() + c2.mu * E.squaredNorm(), 1e-9 * c2.mu * 1e-4);
    }
  }
}

TEST(DamagedLaw, PiolaIsEnergyGradient)
{
  for (double g : {1.0, 0.4, 0.0}) {
    check_damaged_piola_is_energy_gradient<3>(gpd::elastic_constants(rock(), 3, PlaneMode::Strain), g, 0.03);
    check_damaged_piola_is_energy_gradient<2>(gpd::elastic_constants(rock(), 2, PlaneMode::Strain), g, 0.03);
    check_damaged_piola_is_energy_gradient<2>(gpd::elastic_constants(rock(), 2, PlaneMode::Stress), g, 0.03);
  }
}

// A fully damaged particle keeps its compressive bulk response and nothing else: pure
// shear and tension carry no stress, hydrostatic compression the undamaged pressure; the
// out-of-plane plane-strain stress follows the same split.
TEST(DamagedLaw, CompressionKeptShearAndTensionLost)
{
  const Material m = rock();
  const ElasticConstants c = gpd::elastic_constants(m, 3, PlaneMode::Strain);
  const double e = 1e-4;
  Mat3 shear = Mat3::Identity();
  shear(0, 1) = e;
  EXPECT_LT(gpd::svk_cauchy<3>(shear, c, 0.0).cwiseAbs().maxCoeff(), 1e-9 * c.mu * e);
  EXPECT_NEAR(gpd::svk_cauchy<3>(shear, c, 0.5)(0, 1), 0.5 * gpd::svk_cauchy<3>(shear, c, 1.0)(0, 1), 1e-12 * c.mu);
  const Mat3 stretch = (1.0 + e) * Mat3::Identity();
  EXPECT_LT(gpd::svk_cauchy<3>(stretch, c, 0.0).cwiseAbs().maxCoeff(), 1e-9 * c.mu * e);
  const Mat3 squeeze = (1.0 - e) * Mat3::Identity();
  const Mat3 s0 = gpd::svk_cauchy<3>(squeeze, c, 0.0), s1 = gpd::svk_cauchy<3>(squeeze, c, 1.0);
  EXPECT_LT((s0 - s1).cwiseAbs().maxCoeff(), 1e-12 * c.mu);
  EXPECT_LT(s0(0, 0), 0.0);
  // plane strain: in-plane biaxial compression, S33 = K tr E - 2 mu tr E / 3 at g = 1 (= lambda tr E)
  const ElasticConstants c2 = gpd::elastic_constants(m, 2, PlaneMode::Strain);
  const Mat<2> F2 = (1.0 - e) * Mat<2>::Identity();
  const Mat3 p1 = gpd::svk_cauchy<2>(F2, c2, 1.0), p0 = gpd::svk_cauchy<2>(F2, c2, 0.0);
  const double trE = ((1.0 - e) * (1.0 - e) - 1.0);
  const double J = (1.0 - e) * (1.0 - e);
  EXPECT_NEAR(p1(2, 2), c2.lambda3d * trE / J, 1e-9 * std::fabs(c2.lambda3d * trE));
  const double K = c2.lambda + 2.0 * c2.mu / 3.0;
  EXPECT_NEAR(p0(2, 2), K * trE / J, 1e-9 * std::fabs(K * trE));
  EXPECT_NEAR(p0(0, 0), K * trE * (1.0 - e) * (1.0 - e) / J, 1e-9 * std::fabs(K * trE));
}

// ---- compressible neo-Hookean (eqs. 10d-10f) ------------------------------------------

namespace {

template <int D> double nh_energy(const Mat<D> &F, const ElasticConstants &c, double g = 1.0)
{
  Mat<D> P;
  double w;
  gpd::neohookean_piola<D>(F, c, P, w, g);
  return w;
}

template <int D> Mat<D> nh_piola(const Mat<D> &F, const ElasticConstants &c, double g = 1.0)
{
  Mat<D> P;
  double w;
  gpd::neohookean_piola<D>(F, c, P, w, g);
  return P;
}

// P = dW/dF by central differences, at moderate and large deformations
template <int D> void check_nh_piola_is_energy_gradient(const ElasticConstants &c, double g, double amp, int seed)
{
  std::mt19937 rng(seed);
  for (int trial = 0; trial < 20; ++trial) {
    const Mat<D> F = random_near_identity<D>(rng, amp);
    if (F.determinant() < 0.2) continue;
    const Mat<D> P = nh_piola<D>(F, c, g);
    const Mat<D> fd = energy_gradient_fd<D>([&](const Mat<D> &G) { return nh_energy<D>(G, c, g); }, F, 1e-6);
    EXPECT_LT((P - fd).cwiseAbs().maxCoeff(), 1e-6 * (1.0 + P.cwiseAbs().maxCoeff()))
        << "D " << D << " g " << g << " mode " << int(c.mode);
  }
}

}    // namespace

TEST(NeoHookean, LawNames)
{
  gpd::ElasticLaw law = gpd::ElasticLaw::NeoHookean;
  EXPECT_TRUE(gpd::parse_elastic_law("svk", law));
  EXPECT_EQ(law, gpd::ElasticLaw::StVenantKirchhoff);
  EXPECT_TRUE(gpd::parse_elastic_law("neohookean", law));
  EXPECT_EQ(law, gpd::ElasticLaw::NeoHookean);
  EXPECT_FALSE(gpd::parse_elastic_law("mooney", law));
  EXPECT_STREQ(gpd::elastic_law_name(gpd::ElasticLaw::NeoHookean), "neohookean");
  EXPECT_STREQ(gpd::elastic_law_name(gpd::ElasticLaw::StVenantKirchhoff), "svk");
}

TEST(NeoHookean, ZeroAtIdentityAndHandValue)
{
  const ElasticConstants c = gpd::elastic_constants(rock(1.0, 0.25, 1.0), 3, PlaneMode::Strain);
  Mat3 P;
  double w = -1.0;
  ASSERT_TRUE(gpd::neohookean_piola<3>(Mat3::Identity(), c, P, w));
  EXPECT_EQ(w, 0.0);
  EXPECT_LT(P.cwiseAbs().maxCoeff(), 1e-16);
  // F = diag(a, 1, 1): P11 = mu (a - 1/a) + lambda ln a / a, P22 = lambda ln a,
  // W = mu/2 (a^2 - 1 - 2 ln a) + lambda/2 (ln a)^2
  const double a = 0.6, l = lam(1.0, 0.25), mu = shear(1.0, 0.25);
  Mat3 F = Mat3::Identity();
  F(0, 0) = a;
  ASSERT_TRUE(gpd::neohookean_piola<3>(F, c, P, w));
  EXPECT_NEAR(P(0, 0), mu * (a - 1.0 / a) + l * std::log(a) / a, 1e-15);
  EXPECT_NEAR(P(1, 1), l * std::log(a), 1e-15);
  EXPECT_NEAR(P(2, 2), l * std::log(a), 1e-15);
  EXPECT_NEAR(w, 0.5 * mu * (a * a - 1.0 - 2.0 * std::log(a)) + 0.5 * l * std::log(a) * std::log(a), 1e-15);
  // an inverted or degenerate F is refused with NaN
  F(0, 0) = -0.1;
  EXPECT_FALSE(gpd::neohookean_piola<3>(F, c, P, w));
  EXPECT_TRUE(std::isnan(w));
  Mat<2> P2;
  EXPECT_FALSE(gpd::neohookean_piola<2>(Mat<2>::Zero(), gpd::elastic_constants(rock(1.0, 0.25, 1.0), 2, PlaneMode::Strain), P2, w));
}

// Same lambda, mu as SVK: the two laws agree to first order, the difference is O(strain^2).
TEST(NeoHookean, SmallStrainAgreesWithSvk)
{
  std::mt19937 rng(71);
  const Material m = rock(1.0, 0.27, 1.0);
  for (int dim : {2, 3})
    for (PlaneMode mode : {PlaneMode::Strain, PlaneMode::Stress}) {
      if (dim == 3 && mode == PlaneMode::Stress) continue;
      const ElasticConstants c = gpd::elastic_constants(m, dim, mode);
      for (int trial = 0; trial < 10; ++trial) {
        double prev_ratio = 0.0;
        for (double eps : {1e-2, 1e-3, 1e-4}) {
          double diff = 0.0, size = 0.0;
          if (dim == 3) {
            std::mt19937 r2(100 + trial);
            const Mat3 F = random_near_identity<3>(r2, eps);
            diff = (nh_piola<3>(F, c) - piola<3>(F, c)).cwiseAbs().maxCoeff();
            size = piola<3>(F, c).cwiseAbs().maxCoeff();
            const Mat3 sn = gpd::neohookean_cauchy<3>(F, c), ss = gpd::svk_cauchy<3>(F, c);
            EXPECT_LT((sn - ss).cwiseAbs().maxCoeff(), 10.0 * eps * eps);
          } else {
            std::mt19937 r2(200 + trial);
            const Mat<2> F = random_near_identity<2>(r2, eps);
            diff = (nh_piola<2>(F, c) - piola<2>(F, c)).cwiseAbs().maxCoeff();
            size = piola<2>(F, c).cwiseAbs().maxCoeff();
            const Mat3 sn = gpd::neohookean_cauchy<2>(F, c), ss = gpd::svk_cauchy<2>(F, c);
            EXPECT_LT((sn - ss).cwiseAbs().maxCoeff(), 10.0 * eps * eps);
          }
          EXPECT_LT(diff, 10.0 * eps * eps) << "dim " << dim << " eps " << eps;
          EXPECT_GT(size, 0.1 * eps);
          // the difference falls as eps^2: a factor ~100 per decade
          if (prev_ratio > 0.0) EXPECT_LT(diff, 0.03 * prev_ratio) << "dim " << dim << " eps " << eps;
          prev_ratio = diff;
        }
        (void) rng;
      }
    }
}

TEST(NeoHookean, PiolaIsEnergyGradient)
{
  const Material m = rock(1.0, 0.27, 1.0);
  for (double g : {1.0, 0.5, 0.0}) {
    check_nh_piola_is_energy_gradient<3>(gpd::elastic_constants(m, 3, PlaneMode::Strain), g, 0.4, 81);
    check_nh_piola_is_energy_gradient<2>(gpd::elastic_constants(m, 2, PlaneMode::Strain), g, 0.4, 82);
    check_nh_piola_is_energy_gradient<2>(gpd::elastic_constants(m, 2, PlaneMode::Stress), g, 0.4, 83);
  }
}

TEST(NeoHookean, Objectivity)
{
  std::mt19937 rng(91);
  const Material m = rock(1.0, 0.22, 1.0);
  const ElasticConstants c = gpd::elastic_constants(m, 3, PlaneMode::Strain);
  for (int trial = 0; trial < 20; ++trial) {
    const Mat3 F = random_near_identity<3>(rng, 0.3);
    const Mat3 R = rotation3(0.3 * trial, 1.0 - 0.1 * trial, 0.7);
    EXPECT_NEAR(nh_energy<3>(R * F, c), nh_energy<3>(F, c), 1e-13);
    EXPECT_LT((nh_piola<3>(R * F, c) - R * nh_piola<3>(F, c)).cwiseAbs().maxCoeff(), 1e-13);
    const Mat3 s = gpd::neohookean_cauchy<3>(F, c), sr = gpd::neohookean_cauchy<3>(R * F, c);
    EXPECT_LT((sr - R * s * R.transpose()).cwiseAbs().maxCoeff(), 1e-13);
    EXPECT_LT((s - s.transpose()).cwiseAbs().maxCoeff(), 1e-14);
  }
  // a rigid rotation is stress free
  EXPECT_LT(std::fabs(nh_energy<3>(rotation3(0.7, -1.1, 2.3), c)), 1e-15);
  for (PlaneMode mode : {PlaneMode::Strain, PlaneMode::Stress}) {
    const ElasticConstants c2 = gpd::elastic_constants(m, 2, mode);
    for (int trial = 0; trial < 20; ++trial) {
      const Mat<2> F = random_near_identity<2>(rng, 0.3);
      const double th = 0.7 + 0.4 * trial;
      Mat<2> R;
      R << std::cos(th), -std::sin(th), std::sin(th), std::cos(th);
      Mat3 R3 = Mat3::Identity();
      R3.topLeftCorner<2, 2>() = R;
      EXPECT_NEAR(nh_energy<2>(R * F, c2), nh_energy<2>(F, c2), 1e-13);
      const Mat3 s = gpd::neohookean_cauchy<2>(F, c2), sr = gpd::neohookean_cauchy<2>(R * F, c2);
      EXPECT_LT((sr - R3 * s * R3.transpose()).cwiseAbs().maxCoeff(), 1e-13);
    }
  }
}

// Plane strain is the 3D law with F33 = 1; plane stress the 3D law with F33 such that
// sigma33 = 0 (eq. 10f), also damaged.
TEST(NeoHookean, PlaneModesAreEmbedded3D)
{
  std::mt19937 rng(95);
  const Material m = rock(1.0, 0.31, 1.0);
  const ElasticConstants c3 = gpd::elastic_constants(m, 3, PlaneMode::Strain);
  const ElasticConstants cs = gpd::elastic_constants(m, 2, PlaneMode::Stress);
  const ElasticConstants ce = gpd::elastic_constants(m, 2, PlaneMode::Strain);
  for (double g : {1.0, 0.3}) {
    for (int trial = 0; trial < 20; ++trial) {
      const Mat<2> F = random_near_identity<2>(rng, 0.35);
      if (F.determinant() < 0.3) continue;
      Mat3 F3 = Mat3::Identity();
      F3.topLeftCorner<2, 2>() = F;
      EXPECT_LT((gpd::neohookean_cauchy<2>(F, ce, g) - gpd::neohookean_cauchy<3>(F3, c3, g)).cwiseAbs().maxCoeff(),
                1e-14);
      EXPECT_NEAR(nh_energy<2>(F, ce, g), nh_energy<3>(F3, c3, g), 1e-15);
      Mat<2> P;
      double w, F33 = 0.0;
      gpd::neohookean_piola<2>(F, cs, P, w, g, &F33);
      F3(2, 2) = F33;
      Mat3 P3;
      double w3;
      gpd::neohookean_piola3(F3, c3.lambda3d, c3.mu, g, P3, w3);
      EXPECT_LT(std::fabs(P3(2, 2)), 1e-13) << "g " << g;
      EXPECT_LT((P3.topLeftCorner<2, 2>() - P).cwiseAbs().maxCoeff(), 1e-15);
      EXPECT_EQ(w, w3);
      EXPECT_EQ(gpd::neohookean_cauchy<2>(F, cs, g)(2, 2), 0.0);
    }
  }
}

// Uniaxial compression to 50 %: the neo-Hookean stress grows monotonically in magnitude (in
// uniaxial strain and in uniaxial stress, 3D and 2D), while the SVK stress turns back
// (uniaxial strain: P11 = (lambda + 2 mu) a (a^2 - 1) / 2 peaks at a = 1/sqrt(3)).
TEST(NeoHookean, UniaxialCompressionMonotoneTo50Percent)
{
  const Material m = rock(1.0, 0.25, 1.0);
  const ElasticConstants c3 = gpd::elastic_constants(m, 3, PlaneMode::Strain);
  const ElasticConstants cs = gpd::elastic_constants(m, 2, PlaneMode::Stress);
  double prev_nh = 0.0, prev_svk = 0.0, prev_free = 0.0, prev_ps = 0.0;
  bool svk_turned = false;
  double lateral = 1.0;
  for (int k = 1; k <= 100; ++k) {
    const double a = 1.0 - 0.005 * k;    // stretch down to 0.5
    // uniaxial strain: F = diag(a, 1, 1); Cauchy sigma11 = P11 (J = a)
    Mat3 F = Mat3::Identity();
    F(0, 0) = a;
    const double s_nh = gpd::neohookean_cauchy<3>(F, c3)(0, 0);
    const double s_svk = gpd::svk_cauchy<3>(F, c3)(0, 0);
    EXPECT_LT(s_nh, prev_nh) << "a " << a;
    if (s_svk > prev_svk) svk_turned = true;
    prev_nh = s_nh;
    prev_svk = s_svk;
    // uniaxial stress, 3D: lateral stretch b with sigma22 = 0 (bisection)
    double lo = 0.5, hi = 3.0;
    for (int it = 0; it < 200; ++it) {
      const double b = 0.5 * (lo + hi);
      Mat3 G = Mat3::Identity();
      G(0, 0) = a;
      G(1, 1) = G(2, 2) = b;
      if (gpd::neohookean_cauchy<3>(G, c3)(1, 1) > 0.0)
        hi = b;
      else
        lo = b;
    }
    Mat3 G = Mat3::Identity();
    G(0, 0) = a;
    G(1, 1) = G(2, 2) = 0.5 * (lo + hi);
    EXPECT_GE(G(1, 1), lateral - 1e-12);    // the sides bulge monotonically
    lateral = G(1, 1);
    const Mat3 sf = gpd::neohookean_cauchy<3>(G, c3);
    EXPECT_LT(sf(0, 0), prev_free) << "a " << a;
    prev_free = sf(0, 0);
    // 2D plane stress, F = diag(a, 1): sigma11 monotone, sigma33 = 0
    Mat<2> F2 = Mat<2>::Identity();
    F2(0, 0) = a;
    const Mat3 sp = gpd::neohookean_cauchy<2>(F2, cs);
    EXPECT_LT(sp(0, 0), prev_ps) << "a " << a;
    prev_ps = sp(0, 0);
  }
  EXPECT_TRUE(svk_turned);    // the reason for the law
  // at 50 % uniaxial strain, the hand value sigma11 = mu (a - 1/a) + lambda ln a / a
  const double l = lam(1.0, 0.25), mu = shear(1.0, 0.25);
  EXPECT_NEAR(prev_nh, mu * (0.5 - 2.0) + l * std::log(0.5) / 0.5, 1e-14);
}

// Damaged law: g = 1 is the undamaged law, a fully damaged particle keeps only its compressive
// volumetric response (as the SVK split, eq. 10e).
TEST(NeoHookean, DamagedSplit)
{
  const Material m = rock(1.0, 0.25, 1.0);
  const ElasticConstants c = gpd::elastic_constants(m, 3, PlaneMode::Strain);
  std::mt19937 rng(97);
  for (int trial = 0; trial < 10; ++trial) {
    const Mat3 F = random_near_identity<3>(rng, 0.2);
    Mat3 P1, Pg;
    double w1, wg;
    gpd::neohookean_piola3(F, c.lambda3d, c.mu, 1.0, P1, w1);
    gpd::neohookean_piola3(F, c.lambda3d, c.mu, 1.0 - 1e-15, Pg, wg);    // the split branch
    EXPECT_LT((P1 - Pg).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_NEAR(w1, wg, 1e-14);
  }
  const double e = 1e-2;
  Mat3 shear = Mat3::Identity();
  shear(0, 1) = e;
  EXPECT_LT(gpd::neohookean_cauchy<3>(shear, c, 0.0).cwiseAbs().maxCoeff(), 1e-12);
  const Mat3 stretch = (1.0 + e) * Mat3::Identity();
  EXPECT_LT(gpd::neohookean_cauchy<3>(stretch, c, 0.0).cwiseAbs().maxCoeff(), 1e-15);
  const Mat3 squeeze = (1.0 - e) * Mat3::Identity();
  EXPECT_LT((gpd::neohookean_cauchy<3>(squeeze, c, 0.0) - gpd::neohookean_cauchy<3>(squeeze, c, 1.0))
                .cwiseAbs()
                .maxCoeff(),
            1e-15);
  EXPECT_LT(gpd::neohookean_cauchy<3>(squeeze, c, 0.0)(0, 0), 0.0);
}

TEST(Timestep, StabilityLimitIsSafetyOne)
{
  gpd::SolidSettings s;
  s.h = 1.5e-3;
  s.dt_safety = 0.3;
  const gpd::SolidModel model(s, 2, {rock()}, {-1, 0}, gpd::TypePairTable<int>(1, 1));
  EXPECT_NEAR(model.stability_limit(), model.stable_time_step(0.0) / 0.3, 1e-22);
  EXPECT_EQ(model.law(), gpd::ElasticLaw::StVenantKirchhoff);
}

// The solid model picks the law; an inverted particle of the neo-Hookean law (a damaged one:
// the pair stops the run for an undamaged one) carries no stress and no energy.
TEST(NeoHookean, SolidModelSelectsTheLaw)
{
  gpd::SolidSettings s;
  s.h = 1.5e-3;
  const Material m = rock();
  Mat3 F = Mat3::Identity();
  F(0, 0) = 0.6;
  const ElasticConstants c = gpd::elastic_constants(m, 3, PlaneMode::Strain);
  for (gpd::ElasticLaw law : {gpd::ElasticLaw::StVenantKirchhoff, gpd::ElasticLaw::NeoHookean}) {
    s.law = law;
    const gpd::SolidModel model(s, 3, {m}, {-1, 0}, gpd::TypePairTable<int>(1, 1));
    Mat3 P;
    double w;
    model.piola<3>(F, 1, 0.7, P, w);
    Mat3 Pref;
    double wref;
    if (law == gpd::ElasticLaw::NeoHookean) {
      gpd::neohookean_piola<3>(F, c, Pref, wref, 0.7);
      EXPECT_TRUE((model.cauchy<3>(F, 1, 0.7) - gpd::neohookean_cauchy<3>(F, c, 0.7)).isZero(0.0));
    } else {
      gpd::svk_piola<3>(F, c, Pref, wref, 0.7);
      EXPECT_TRUE((model.cauchy<3>(F, 1, 0.7) - gpd::svk_cauchy<3>(F, c, 0.7)).isZero(0.0));
    }
    EXPECT_TRUE((P - Pref).isZero(0.0));
    EXPECT_EQ(w, wref);
    EXPECT_GT(std::fabs(model.cauchy<3>(F, 1, 0.7)(0, 0)), 0.0);
    Mat3 G = F;
    G(0, 0) = -0.2;    // inverted
    model.piola<3>(G, 1, 0.3, P, w);
    if (law == gpd::ElasticLaw::NeoHookean) {
      EXPECT_TRUE(P.isZero(0.0));
      EXPECT_EQ(w, 0.0);
      EXPECT_TRUE(model.cauchy<3>(G, 1, 0.3).isZero(0.0));
    } else {
      EXPECT_TRUE(P.allFinite());    // SVK is defined there (and wrong)
    }
  }
}

// The pair hands fix gpd/damage the Cauchy stresses of its own evaluation of the law
// (piola_cauchy): its P must be the bits of piola(), its sigma the bits of cauchy(), and
// sigma = P F^T / J (with the out-of-plane stretch of plane stress), for both laws, both
// plane modes, damaged or not, in the non-linear range.
namespace {
template <int D> void check_piola_cauchy(gpd::ElasticLaw law, PlaneMode mode, std::mt19937 &rng)
{
  gpd::SolidSettings s;
  s.law = law;
  s.plane = mode;
  s.h = 1.5e-3;
  std::vector<Material> mats{rock()};
  const gpd::TypePairTable<int> bonded(1, 1);
  const gpd::SolidModel model(s, D, mats, std::vector<int>{-1, 0}, bonded);
  for (int c = 0; c < 200; ++c) {
    const Mat<D> F = random_near_identity<D>(rng, 0.05);
    for (double g : {1.0, 0.4}) {
      Mat<D> P1, P2;
      double w1 = 0.0, w2 = 0.0, v[6];
      model.piola<D>(F, 1, g, P1, w1);
      model.piola_cauchy<D>(F, 1, g, P2, w2, v);
      const gpd::Voigt6 sig = Eigen::Map<const gpd::Voigt6>(v);
      EXPECT_TRUE(P1 == P2);
      EXPECT_EQ(w1, w2);
      EXPECT_TRUE(sig == gpd::to_voigt(model.cauchy<D>(F, 1, g)));
      // sigma = P F^T / J as Eigen evaluates it (the stresses before the pair kept them)
      Mat3 ref = Mat3::Zero();
      if constexpr (D == 3) {
        ref = P1 * F.transpose() / F.determinant();
      } else if (mode == PlaneMode::Strain && law == gpd::ElasticLaw::StVenantKirchhoff) {
        ref.topLeftCorner<2, 2>() = P1 * F.transpose() / F.determinant();
        ref(2, 2) = sig[2];
      }
      if (D == 3 || (mode == PlaneMode::Strain && law == gpd::ElasticLaw::StVenantKirchhoff)) {
        EXPECT_TRUE(sig == gpd::to_voigt(ref)) << "D " << D << " diff " << (sig - gpd::to_voigt(ref)).transpose();
      }
    }
  }
}
}    // namespace

TEST(Elastic, PiolaCauchyIsPiolaAndCauchy)
{
  std::mt19937 rng(17);
  for (gpd::ElasticLaw law : {gpd::ElasticLaw::StVenantKirchhoff, gpd::ElasticLaw::NeoHookean}) {
    check_piola_cauchy<3>(law, PlaneMode::Strain, rng);
    check_piola_cauchy<2>(law, PlaneMode::Strain, rng);
    check_piola_cauchy<2>(law, PlaneMode::Stress, rng);
  }
}
