// Hourglass control and energy/force consistency: the analytic bond forces (elastic and
// hourglass) must be minus the gradient of the corresponding total energy, which is what
// makes pe + ke conserved in a Verlet run.
#include "corrected_sph.h"
#include "elastic.h"
#include "hourglass.h"
#include "kernel.h"
#include "material.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

using gpd::Kernel;
using gpd::KernelType;
using gpd::Mat;
using gpd::Vec;

TEST(Hourglass, ErrorVanishesForAffineMotion)
{
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 100; ++k) {
    Mat<3> A;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) A(a, b) = (a == b) + 0.5 * u(rng);
    const Vec<3> X(u(rng), u(rng), u(rng));
    const Vec<3> x = A * X;
    const Vec<3> e = gpd::hourglass_error<3>(x, X, A, A);
    EXPECT_LT(e.norm(), 1e-12 * X.norm());

    Mat<2> A2 = A.topLeftCorner<2, 2>();
    const Vec<2> X2(u(rng), u(rng));
    EXPECT_LT(gpd::hourglass_error<2>(Vec<2>(A2 * X2), X2, A2, A2).norm(), 1e-12 * X2.norm());
  }
  // hand value: x = (1, 0), X = (1, 0), F_i = 2 I, F_j = 0 -> e = x - X = 0;
  // F_i = F_j = 0 -> e = x.
  const Vec<2> x(1.0, 0.5), X(1.0, 0.0);
  EXPECT_TRUE(gpd::hourglass_error<2>(x, X, Mat<2>::Zero(), Mat<2>::Zero()).isApprox(x));
  EXPECT_TRUE(gpd::hourglass_error<2>(x, X, Mat<2>(2.0 * Mat<2>::Identity()), Mat<2>::Zero()).isApprox(Vec<2>(0.0, 0.5)));
  // antisymmetric in the bond direction: e_ji = -e_ij
  Mat<2> Fi, Fj;
  Fi << 1.1, 0.2, -0.1, 0.9;
  Fj << 0.95, -0.05, 0.3, 1.2;
  const Vec<2> eij = gpd::hourglass_error<2>(x, X, Fi, Fj);
  const Vec<2> eji = gpd::hourglass_error<2>(Vec<2>(-x), Vec<2>(-X), Fj, Fi);
  EXPECT_LT((eij + eji).norm(), 1e-15);
}

TEST(Hourglass, StiffnessFormulaSymmetryAndZero)
{
  // by hand: c = 0.1, E_i = 1, E_j = 3 -> E_ij = 2*3/4 = 1.5; V = 2, 0.5; W = 4; r0 = 2
  // k = 0.1 * 1.5 * 2 * 0.5 * 4 / 4 = 0.15
  EXPECT_NEAR(gpd::hourglass_stiffness(0.1, 1.0, 3.0, 2.0, 0.5, 4.0, 2.0), 0.15, 1e-15);
  // equal moduli: E_ij = E
  EXPECT_NEAR(gpd::hourglass_stiffness(0.2, 5e9, 5e9, 1e-6, 1e-6, 3e5, 1e-3), 0.2 * 5e9 * 1e-12 * 3e5 / 1e-6,
              1e-12 * 0.2 * 5e9 * 1e-12 * 3e5 / 1e-6);
  EXPECT_EQ(gpd::hourglass_stiffness(0.0, 1.0, 3.0, 2.0, 0.5, 4.0, 2.0), 0.0);
  EXPECT_EQ(gpd::hourglass_stiffness(0.1, 1.0, 3.0, 2.0, 0.5, 4.0, 0.0), 0.0);

  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(0.1, 10.0);
  for (int k = 0; k < 1000; ++k) {
    const double c = 0.05 * u(rng), Ei = 1e9 * u(rng), Ej = 1e9 * u(rng), Vi = 1e-6 * u(rng),
                 Vj = 1e-6 * u(rng), W = 1e4 * u(rng), r = 1e-3 * u(rng);
    const double kij = gpd::hourglass_stiffness(c, Ei, Ej, Vi, Vj, W, r);
    const double kji = gpd::hourglass_stiffness(c, Ej, Ei, Vj, Vi, W, r);
    EXPECT_GT(kij, 0.0);
    // Both sides of a bond evaluate k independently; they must agree to round-off.
    EXPECT_NEAR(kij, kji, 4e-16 * kij);
  }
}

namespace {

// A small 2D or 3D block with reference positions X, volumes V, moduli E, bonds within
// the kernel support, and helpers to evaluate F, the energies and the analytic forces.
template <int D> struct Block {
  std::vector<Vec<D>> X;
  std::vector<double> V, E;
  std::vector<std::vector<int>> nb;           // bond partners
  std::vector<std::vector<Vec<D>>> g;         // g_ij = V_j grad W(X_ij)
  std::vector<std::vector<double>> k;         // hourglass stiffness
  std::vector<Mat<D>> L;
  double dx;

  Block(int n, double dx_, const Kernel &W, double c_hg, std::mt19937 &rng) : dx(dx_)
  {
    std::uniform_real_distribution<double> uv(0.7, 1.3), uE(0.5, 2.0), up(-0.2, 0.2);
    int total = 1;
    for (int a = 0; a < D; ++a) total *= n;
    for (int p = 0; p < total; ++p) {
      Vec<D> x;
      int rest = p;
      for (int a = 0; a < D; ++a) {
        x[a] = (rest % n + up(rng)) * dx;    // slightly irregular reference lattice
        rest /= n;
      }
      X.push_back(x);
      V.push_back(uv(rng) * std::pow(dx, D));
      E.push_back(uE(rng));
    }
    const int N = total;
    nb.resize(N);
    g.resize(N);
    k.resize(N);
    L.resize(N);
    for (int i = 0; i < N; ++i) {
      Mat<D> M = Mat<D>::Zero();
      for (int j = 0; j < N; ++j) {
        if (j == i) continue;
        const Vec<D> Xij = X[j] - X[i];
        const double r = Xij.norm();
        if (r >= W.support()) continue;
        nb[i].push_back(j);
        g[i].push_back(V[j] * W.gradient<D>(Xij));
        k[i].push_back(gpd::hourglass_stiffness(c_hg, E[i], E[j], V[i], V[j], W.value(r), r));
        gpd::add_to_shape_matrix<D>(M, 1.0, g[i].back(), Xij);
      }
      if (!gpd::correction_from_shape<D>(M, L[i])) throw std::runtime_error("fragment in test block");
    }
  }

  int size() const { return static_cast<int>(X.size()); }

  std::vector<Mat<D>> deformation(const std::vector<Vec<D>> &x) const
  {
    std::vector<Mat<D>> F(size());
    for (int i = 0; i < size(); ++i) {
      Mat<D> G = Mat<D>::Zero();
      for (size_t b = 0; b < nb[i].size(); ++b)
        gpd::add_to_deformation_sum<D>(G, 1.0, Vec<D>(x[nb[i][b]] - x[i]), g[i][b]);
      F[i] = gpd::deformation_gradient<D>(G, L[i]);
    }
    return F;
  }

  // Pi_hg = sum over bonds (each once) k |e|^2 / 2
  double hourglass_energy(const std::vector<Vec<D>> &x) const
  {
    const std::vector<Mat<D>> F = deformation(x);
    double pi = 0.0;
    for (int i = 0; i < size(); ++i)
      for (size_t b = 0; b < nb[i].size(); ++b) {
        const int j = nb[i][b];
        if (j < i) continue;
        const Vec<D> e = gpd::hourglass_error<D>(Vec<D>(x[j] - x[i]), Vec<D>(X[j] - X[i]), F[i], F[j]);
        pi += 0.5 * k[i][b] * e.squaredNorm();
      }
    return pi;
  }

  // analytic force of hourglass.h: direct k e on i, plus P_hg through A = P_hg L
  std::vector<Vec<D>> hourglass_force(const std::vector<Vec<D>> &x) const
  {
    const std::vector<Mat<D>> F = deformation(x);
    std::vector<Vec<D>> f(size(), Vec<D>::Zero());
    std::vector<Mat<D>> A(size());
    for (int i = 0; i < size(); ++i) {
      Mat<D> P = Mat<D>::Zero();
      for (size_t b = 0; b < nb[i].size(); ++b) {
        const int j = nb[i][b];
        const Vec<D> Xij = X[j] - X[i];
        const Vec<D> e = gpd::hourglass_error<D>(Vec<D>(x[j] - x[i]), Xij, F[i], F[j]);
        f[i] += k[i][b] * e;
        P -= k[i][b] * e * Xij.transpose();
      }
      P /= 2.0 * V[i];
      A[i] = P * L[i];
    }
    for (int i = 0; i < size(); ++i)
      for (size_t b = 0; b < nb[i].size(); ++b)
        f[i] += gpd::stress_bond_force<D>(1.0, V[i], A[i], A[nb[i][b]], g[i][b]);
    return f;
  }

  double elastic_energy(const std::vector<Vec<D>> &x, const gpd::ElasticConstants &c) const
  {
    const std::vector<Mat<D>> F = deformation(x);
    double pi = 0.0;
    for (int i = 0; i < size(); ++i) {
      Mat<D> P;
      double w;
      gpd::svk_piola<D>(F[i], c, P, w);
      pi += V[i] * w;
    }
    return pi;
  }

  std::vector<Vec<D>> elastic_force(const std::vector<Vec<D>> &x, const gpd::ElasticConstants &c) const
  {
    const std::vector<Mat<D>> F = deformation(x);
    std::vector<Mat<D>> A(size());
    for (int i = 0; i < size(); ++i) {
      Mat<D> P;
      double w;
      gpd::svk_piola<D>(F[i], c, P, w);
      A[i] = P * L[i];
    }
    std::vector<Vec<D>> f(size(), Vec<D>::Zero());
    for (int i = 0; i < size(); ++i)
      for (size_t b = 0; b < nb[i].size(); ++b)
        f[i] += gpd::stress_bond_force<D>(1.0, V[i], A[i], A[nb[i][b]], g[i][b]);
    return f;
  }
};

// max_i |f_i + dPi/dx_i| / max_i |f_i| with central differences of Pi
template <int D, class Energy, class Force>
double gradient_mismatch(const Block<D> &blk, const std::vector<Vec<D>> &x, Energy energy, Force force,
                         double step, Vec<D> &total_force)
{
  const std::vector<Vec<D>> f = force(x);
  double fmax = 0.0, err = 0.0;
  total_force.setZero();
  for (int i = 0; i < blk.size(); ++i) {
    total_force += f[i];
    for (int a = 0; a < D; ++a) {
      std::vector<Vec<D>> xp = x, xm = x;
      xp[i][a] += step;
      xm[i][a] -= step;
      const double fd = -(energy(xp) - energy(xm)) / (2.0 * step);
      err = std::max(err, std::fabs(f[i][a] - fd));
      fmax = std::max(fmax, std::fabs(f[i][a]));
    }
  }
  return err / fmax;
}

template <int D>
std::vector<Vec<D>> deformed(const Block<D> &blk, const Mat<D> &A, double noise, std::mt19937 &rng)
{
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Vec<D>> x(blk.size());
  for (int i = 0; i < blk.size(); ++i) {
    Vec<D> r;
    for (int a = 0; a < D; ++a) r[a] = u(rng);
    x[i] = A * blk.X[i] + noise * blk.dx * r;
  }
  return x;
}

template <int D> Mat<D> macro_strain(std::mt19937 &rng, double amp)
{
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Mat<D> A;
  for (int a = 0; a < D; ++a)
    for (int b = 0; b < D; ++b) A(a, b) = (a == b) + amp * u(rng);
  return A;
}

}    // namespace

// Hourglass forces are the exact gradient of Pi_hg: 2D 5x5 block, x = X + 1e-3 dx noise,
// and on top of a finite macroscopic deformation.
TEST(Hourglass, ForceIsGradientOfEnergy2D)
{
  std::mt19937 rng(11);
  const double dx = 0.1;
  for (KernelType t : {KernelType::CubicSpline, KernelType::WendlandC2}) {
    const Kernel W(t, 2, 1.5 * dx);
    const Block<2> blk(5, dx, W, 0.1, rng);
    auto energy = [&](const std::vector<Vec<2>> &x) { return blk.hourglass_energy(x); };
    auto force = [&](const std::vector<Vec<2>> &x) { return blk.hourglass_force(x); };
    for (double amp : {0.0, 0.1}) {
      const std::vector<Vec<2>> x = deformed<2>(blk, macro_strain<2>(rng, amp), 1e-3, rng);
      Vec<2> total;
      const double mismatch = gradient_mismatch<2>(blk, x, energy, force, 1e-7 * dx, total);
      EXPECT_LT(mismatch, 1e-5) << gpd::kernel_name(t) << " amp " << amp;
      // the force is internal: it sums to zero (momentum conservation)
      double fsum = 0.0;
      for (const Vec<2> &fi : force(x)) fsum += fi.norm();
      EXPECT_LT(total.norm(), 1e-12 * fsum);
    }
    // affine motion: no hourglass energy, no hourglass force
    const std::vector<Vec<2>> xa = deformed<2>(blk, macro_strain<2>(rng, 0.2), 0.0, rng);
    EXPECT_LT(blk.hourglass_energy(xa), 1e-25);
    for (const Vec<2> &fi : blk.hourglass_force(xa)) EXPECT_LT(fi.norm(), 1e-14);
  }
}

TEST(Hourglass, ForceIsGradientOfEnergy3D)
{
  std::mt19937 rng(12);
  const double dx = 1.0;
  const Kernel W(KernelType::WendlandC2, 3, 1.3 * dx);
  const Block<3> blk(3, dx, W, 0.2, rng);
  auto energy = [&](const std::vector<Vec<3>> &x) { return blk.hourglass_energy(x); };
  auto force = [&](const std::vector<Vec<3>> &x) { return blk.hourglass_force(x); };
  const std::vector<Vec<3>> x = deformed<3>(blk, macro_strain<3>(rng, 0.1), 1e-3, rng);
  Vec<3> total;
  EXPECT_LT(gradient_mismatch<3>(blk, x, energy, force, 1e-7 * dx, total), 1e-5);
}

// Elastic forces f_i = sum_j V_i (A_i + A_j) g_ij, A = P L, are the exact gradient of
// sum_i V_i W(F_i) (random volumes and an irregular reference lattice, so a swapped V_i/V_j
// or a missing term would show).
TEST(ElasticForce, ForceIsGradientOfEnergy2D)
{
  std::mt19937 rng(13);
  const double dx = 0.1;
  gpd::Material m;
  m.youngs = 1.0;
  m.poisson = 0.27;
  m.density = 1.0;
  for (gpd::PlaneMode mode : {gpd::PlaneMode::Strain, gpd::PlaneMode::Stress})
    for (KernelType t : {KernelType::CubicSpline, KernelType::WendlandC2}) {
      const gpd::ElasticConstants c = gpd::elastic_constants(m, 2, mode);
      const Kernel W(t, 2, 1.5 * dx);
      const Block<2> blk(5, dx, W, 0.0, rng);
      auto energy = [&](const std::vector<Vec<2>> &x) { return blk.elastic_energy(x, c); };
      auto force = [&](const std::vector<Vec<2>> &x) { return blk.elastic_force(x, c); };
      for (double amp : {0.0, 0.05}) {
        const std::vector<Vec<2>> x = deformed<2>(blk, macro_strain<2>(rng, amp), 1e-3, rng);
        Vec<2> total;
        const double mismatch = gradient_mismatch<2>(blk, x, energy, force, 1e-7 * dx, total);
        EXPECT_LT(mismatch, 1e-5) << gpd::kernel_name(t) << " amp " << amp;
        double fsum = 0.0;
        for (const Vec<2> &fi : force(x)) fsum += fi.norm();
        EXPECT_LT(total.norm(), 1e-12 * fsum);
      }
    }
}

TEST(ElasticForce, ForceIsGradientOfEnergy3D)
{
  std::mt19937 rng(14);
  const double dx = 1.0;
  gpd::Material m;
  m.youngs = 1.0;
  m.poisson = 0.21;
  m.density = 1.0;
  const gpd::ElasticConstants c = gpd::elastic_constants(m, 3, gpd::PlaneMode::Strain);
  const Kernel W(KernelType::CubicSpline, 3, 1.3 * dx);
  const Block<3> blk(3, dx, W, 0.0, rng);
  auto energy = [&](const std::vector<Vec<3>> &x) { return blk.elastic_energy(x, c); };
  auto force = [&](const std::vector<Vec<3>> &x) { return blk.elastic_force(x, c); };
  const std::vector<Vec<3>> x = deformed<3>(blk, macro_strain<3>(rng, 0.05), 1e-3, rng);
  Vec<3> total;
  EXPECT_LT(gradient_mismatch<3>(blk, x, energy, force, 1e-7 * dx, total), 1e-5);
  double fsum = 0.0;
  for (const Vec<3> &fi : force(x)) fsum += fi.norm();
  EXPECT_LT(total.norm(), 1e-12 * fsum);
}

// A rigid rotation of the block produces no elastic force.
TEST(ElasticForce, RigidRotationNoForce)
{
  std::mt19937 rng(15);
  const double dx = 1.0;
  gpd::Material m;
  m.youngs = 1.0;
  m.poisson = 0.25;
  m.density = 1.0;
  const gpd::ElasticConstants c = gpd::elastic_constants(m, 2, gpd::PlaneMode::Strain);
  const Block<2> blk(5, dx, Kernel(KernelType::WendlandC2, 2, 1.5 * dx), 0.1, rng);
  Mat<2> R;
  R << std::cos(0.7), -std::sin(0.7), std::sin(0.7), std::cos(0.7);
  std::vector<Vec<2>> x(blk.size());
  for (int i = 0; i < blk.size(); ++i) x[i] = R * blk.X[i] + Vec<2>(3.0, -2.0);
  for (const Vec<2> &fi : blk.elastic_force(x, c)) EXPECT_LT(fi.norm(), 1e-13);
  for (const Vec<2> &fi : blk.hourglass_force(x)) EXPECT_LT(fi.norm(), 1e-13);
  EXPECT_LT(blk.elastic_energy(x, c), 1e-25);
}
