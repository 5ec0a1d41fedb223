// Damage index and stiffness factor (core/damage_index.h, theory eqs. 10c and 24) and the
// kernel average of the stress over the intact support (core/smoothing.h, eq. 21a).
#include "bond_cloud.h"
#include "damage_index.h"
#include "smoothing.h"

#include <gtest/gtest.h>

#include <vector>

namespace {

std::vector<gpd::Vec<2>> square(int n)
{
  std::vector<gpd::Vec<2>> X;
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) X.push_back(gpd::Vec<2>(a, b));
  return X;
}

}    // namespace

TEST(DamageIndex, KernelWeightedBrokenFraction)
{
  const std::vector<gpd::Vec<2>> X = square(7);
  const gpd::Kernel W(gpd::KernelType::CubicSpline, 2, 1.5);
  const int c = 3 * 7 + 3;    // centre particle (3, 3)
  // break the bonds of the centre that point to x > 3
  gpd_test::BondCloud<2> cloud(X, std::vector<double>(X.size(), 1.0), W,
                               [&](int i, int j) { return (i == c || j == c) && X[j][0] + X[i][0] > 6.0 + 1e-9; });
  const gpd::BondTable t = cloud.table();
  double wsum = 0.0, wbroken = 0.0;
  for (int k = 0; k < t.bonds(c); ++k) {
    const double w = W.value(t.ref_length(c, k));
    wsum += w;
    if (t.X(c, k)[0] > 0.0) wbroken += w;
  }
  EXPECT_NEAR(gpd::broken_fraction(t, c, W, true), wbroken / wsum, 1e-15);
  // the bonds with X.x > 0: less than half (those with X.x = 0 stay), more than a third
  EXPECT_GT(wbroken / wsum, 0.33);
  EXPECT_LT(wbroken / wsum, 0.5);
  EXPECT_NEAR(gpd::stiffness_factor(t, c, W), 1.0 - wbroken / wsum, 1e-15);
  // an intact particle and one without bonds
  EXPECT_EQ(gpd::broken_fraction(t, 0, W, true), 0.0);
  EXPECT_EQ(gpd::stiffness_factor(t, 0, W), 1.0);
  // flaw bonds count in D_i but not in the stiffness factor
  for (int k = 0; k < t.bonds(c); ++k)
    if (!t.intact(c, k)) cloud.bits[t.slot(c, k)] = gpd::bond_bits::kFlaw;
  const gpd::BondTable t2 = cloud.table();
  EXPECT_NEAR(gpd::broken_fraction(t2, c, W, true), wbroken / wsum, 1e-15);
  EXPECT_EQ(gpd::broken_fraction(t2, c, W, false), 0.0);
  EXPECT_EQ(gpd::stiffness_factor(t2, c, W), 1.0);
}

TEST(Smoothing, UniformStressIsKeptAndCracksAreNotCrossed)
{
  const std::vector<gpd::Vec<2>> X = square(8);
  const gpd::Kernel W(gpd::KernelType::WendlandC2, 2, 1.4);
  std::vector<double> V(X.size());
  for (size_t k = 0; k < X.size(); ++k) V[k] = 0.8 + 0.05 * (k % 7);
  // a crack along x = 3.5
  const gpd_test::BondCloud<2> cloud(X, V, W, [&](int i, int j) { return (X[i][0] - 3.5) * (X[j][0] - 3.5) < 0.0; });
  const gpd::BondTable t = cloud.table();
  std::vector<double> sigma(6 * X.size());
  for (size_t k = 0; k < X.size(); ++k)
    for (int q = 0; q < 6; ++q) sigma[6 * k + q] = (X[k][0] < 3.5 ? 1.0 : 100.0) * (q + 1);
  auto all = [](int) { return true; };
  for (size_t i = 0; i < X.size(); ++i) {
    double out[6];
    gpd::smoothed_stress(t, W, sigma.data(), V.data(), (int) i, all, out);
    // each side is uniform and the average never reaches across the crack: exact
    for (int q = 0; q < 6; ++q) EXPECT_DOUBLE_EQ(out[q], sigma[6 * i + q]) << "particle " << i;
  }
  // a particle that carries no stress is left out of the average
  const std::vector<double> flat(6 * X.size(), 2.0);
  std::vector<double> mixed = flat;
  for (int q = 0; q < 6; ++q) mixed[6 * 0 + q] = 1e9;    // particle 0: no material
  double out[6];
  gpd::smoothed_stress(t, W, mixed.data(), V.data(), 1, [](int j) { return j != 0; }, out);
  for (int q = 0; q < 6; ++q) EXPECT_DOUBLE_EQ(out[q], 2.0);
}
