// The force evaluation of pair gpd/bond as its passes over a bond table (core/corrected_sph.h):
// on an irregular cloud with broken bonds and hourglass control, the forces are the exact
// negative gradient of the elastic plus hourglass energy (central differences), they sum to
// zero (linear momentum), and the hourglass terms vanish for an affine motion.
#include "bond_cloud.h"
#include "corrected_sph.h"
#include "elastic.h"
#include "hourglass.h"
#include "kernel.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

using gpd::Kernel;
using gpd::KernelType;
using gpd::Mat;
using gpd::Vec;

namespace {

template <int D> struct Evaluation {
  double energy = 0.0;
  std::vector<Vec<D>> force;
};

// The three passes of PairGPDBond::compute_dim on a cloud without ghosts.
template <int D>
Evaluation<D> evaluate(const gpd_test::BondCloud<D> &cloud, const std::vector<double> &k_hg, const std::vector<double> &x,
                       const gpd::ElasticConstants &c)
{
  const gpd::BondTable t = cloud.table();
  const int n = (int) cloud.X.size();
  std::vector<double> F(9 * n, 0.0), A(9 * n, 0.0), L(9 * n, 0.0);
  std::vector<int> fragment(n, 0);
  Evaluation<D> out;
  out.force.assign(n, Vec<D>::Zero());
  auto none = [](int, const Vec<D> &, const Vec<D> &) {};
  for (int i = 0; i < n; ++i) {
    Mat<D> Li;
    fragment[i] = !gpd::correction_from_shape<D>(gpd::shape_matrix<D>(t, cloud.g.data(), i), Li);
    gpd::store_correction<D>(Li, &L[9 * i]);
    gpd::store_block<D>(
        fragment[i] ? Mat<D>::Identity() : gpd::particle_deformation_gradient<D>(t, cloud.g.data(), x.data(), i, Li),
        &F[9 * i]);
  }
  for (int i = 0; i < n; ++i) {
    if (fragment[i]) continue;
    const Mat<D> Fi = gpd::load_block<D>(&F[9 * i]);
    Mat<D> P;
    double w;
    gpd::svk_piola<D>(Fi, c, P, w);
    const auto hg = gpd::hourglass_sums<D>(t, k_hg.data(), x.data(), F.data(), 9, fragment.data(), i, Fi, none);
    out.force[i] += hg.force;
    const double Vi = cloud.measure[i];
    P -= hg.Q / (2.0 * Vi);
    gpd::store_block<D>(P * gpd::load_correction<D>(&L[9 * i]), &A[9 * i]);
    out.energy += Vi * w + hg.energy;
  }
  auto no_extra = [](int, const Vec<D> &, const Vec<D> &, Vec<D> &) {};
  for (int i = 0; i < n; ++i)
    out.force[i] += gpd::particle_bond_forces<D>(t, cloud.g.data(), x.data(), A.data(), 9, i, cloud.measure[i],
                                                 no_extra, none);
  return out;
}

template <int D> void gradient_check(unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.2, 0.2), uv(0.7, 1.3);
  const int side = D == 2 ? 6 : 4;
  std::vector<Vec<D>> X;
  std::vector<double> V;
  int total = 1;
  for (int a = 0; a < D; ++a) total *= side;
  for (int k = 0; k < total; ++k) {
    Vec<D> p;
    int rest = k;
    for (int a = 0; a < D; ++a) {
      p[a] = rest % side + u(rng);
      rest /= side;
    }
    X.push_back(p);
    V.push_back(uv(rng));
  }
  const Kernel W(KernelType::CubicSpline, D, 1.5);
  // a crack: bonds crossing x = 2.5 with y < 2.5 are broken (symmetric)
  auto broken = [&](int i, int j) { return (X[i][0] - 2.5) * (X[j][0] - 2.5) < 0.0 && X[i][1] < 2.5 && X[j][1] < 2.5; };
  const gpd_test::BondCloud<D> cloud(X, V, W, broken);
  gpd::Material m;
  m.density = 2500.0;
  m.youngs = 1.0;
  m.poisson = 0.22;
  const gpd::ElasticConstants c = gpd::elastic_constants(m, D, gpd::PlaneMode::Strain);
  std::vector<double> k_hg(cloud.partner.size(), 0.0);
  for (size_t s = 0; s < k_hg.size(); ++s) {
    const int i = (int) (s / cloud.slots), j = cloud.partner[s];
    if (j < 0) continue;
    const double r0 = gpd::reference_length(&cloud.ref[3 * s]);
    k_hg[s] = gpd::hourglass_stiffness(1.0, 1.0, 1.0, V[i], V[j], W.value(r0), r0);
  }
  // a non-affine deformation
  Mat<D> A = Mat<D>::Identity();
  A(0, 1) = 0.05;
  A(1, 0) = -0.03;
  std::vector<double> x = cloud.mapped(A, Vec<D>::Zero());
  std::uniform_real_distribution<double> ux(-0.02, 0.02);
  for (double &v : x) v += ux(rng);
  for (size_t i = 0; i < X.size(); ++i)
    for (int d = D; d < 3; ++d) x[3 * i + d] = 0.0;

  const Evaluation<D> e0 = evaluate<D>(cloud, k_hg, x, c);
  Vec<D> total_force = Vec<D>::Zero();
  double fscale = 0.0;
  for (const auto &f : e0.force) {
    total_force += f;
    fscale = std::max(fscale, f.norm());
  }
  EXPECT_LT(total_force.norm(), 1e-13 * fscale * X.size()) << "momentum";
  const double h = 1e-6;
  double worst = 0.0;
  for (size_t i = 0; i < X.size(); i += 3)
    for (int d = 0; d < D; ++d) {
      std::vector<double> xp = x, xm = x;
      xp[3 * i + d] += h;
      xm[3 * i + d] -= h;
      const double dE = (evaluate<D>(cloud, k_hg, xp, c).energy - evaluate<D>(cloud, k_hg, xm, c).energy) / (2.0 * h);
      worst = std::max(worst, std::fabs(dE + e0.force[i][d]) / fscale);
    }
  EXPECT_LT(worst, 1e-6) << "force = -dE/dx, D = " << D;
  std::printf("[ SPH ] D = %d: max |f + dE/dx| / max |f| = %.2e, |sum f| / max |f| = %.1e\n", D, worst,
              total_force.norm() / fscale);
}

}    // namespace

TEST(CorrectedSph, ForcesAreTheEnergyGradient2D)
{
  gradient_check<2>(3);
}

TEST(CorrectedSph, ForcesAreTheEnergyGradient3D)
{
  gradient_check<3>(4);
}

TEST(CorrectedSph, HourglassVanishesForAffineMotion)
{
  std::vector<Vec<2>> X;
  for (int a = 0; a < 5; ++a)
    for (int b = 0; b < 5; ++b) X.push_back(Vec<2>(a, b));
  const Kernel W(KernelType::WendlandC2, 2, 1.5);
  const gpd_test::BondCloud<2> cloud(X, std::vector<double>(X.size(), 1.0), W);
  const gpd::BondTable t = cloud.table();
  Mat<2> A;
  A << 1.1, 0.3, -0.2, 0.9;
  const std::vector<double> x = cloud.mapped(A, Vec<2>(0.5, -1.0));
  std::vector<double> F(9 * X.size(), 0.0);
  std::vector<int> fragment(X.size(), 0);
  std::vector<double> k(cloud.partner.size(), 1.0);
  for (size_t i = 0; i < X.size(); ++i) {
    Mat<2> L;
    ASSERT_TRUE(gpd::correction_from_shape<2>(gpd::shape_matrix<2>(t, cloud.g.data(), (int) i), L));
    gpd::store_block<2>(gpd::particle_deformation_gradient<2>(t, cloud.g.data(), x.data(), (int) i, L), &F[9 * i]);
  }
  for (size_t i = 0; i < X.size(); ++i) {
    int visits = 0;
    const auto hg = gpd::hourglass_sums<2>(t, k.data(), x.data(), F.data(), 9, fragment.data(), (int) i,
                                           gpd::load_block<2>(&F[9 * i]),
                                           [&](int, const Vec<2> &, const Vec<2> &) { ++visits; });
    EXPECT_EQ(visits, cloud.count[i]);
    EXPECT_LT(hg.force.norm(), 1e-13);
    EXPECT_LT(hg.Q.norm(), 1e-13);
    EXPECT_LT(hg.energy, 1e-26);
  }
}
