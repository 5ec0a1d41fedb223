// CellGrid: every pair closer than the cutoff is visited (against all pairs), each point once
// per query, on dense, clustered and sparse sets in 2D and 3D.
#include "cell_grid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>
#include <vector>

namespace {

void check_against_all_pairs(const std::vector<double> &x, int dim, double cutoff)
{
  const int n = (int) x.size() / 3;
  gpd::CellGrid grid;
  grid.build(x.data(), n, dim, cutoff);
  EXPECT_LE((double) grid.cells(), std::max(8.0 * n, 4096.0));
  for (int i = 0; i < n; i++) {
    std::multiset<int> seen;
    grid.for_each_near(&x[3 * i], [&](int j) { seen.insert(j); });
    for (int j : seen) EXPECT_EQ(seen.count(j), 1u) << "point " << j << " visited twice from " << i;
    for (int j = 0; j < n; j++) {
      double r2 = 0.0;
      for (int d = 0; d < dim; d++) r2 += (x[3 * j + d] - x[3 * i + d]) * (x[3 * j + d] - x[3 * i + d]);
      if (r2 < cutoff * cutoff) EXPECT_EQ(seen.count(j), 1u) << "pair " << i << " " << j << " missed";
    }
  }
}

std::vector<double> random_points(int n, int dim, double extent, unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-extent, extent);
  std::vector<double> x(3 * n, 0.0);
  for (int i = 0; i < n; i++)
    for (int d = 0; d < dim; d++) x[3 * i + d] = u(rng);
  return x;
}

}    // namespace

TEST(CellGrid, DenseRandom3D) { check_against_all_pairs(random_points(600, 3, 1.0, 1), 3, 0.3); }
TEST(CellGrid, DenseRandom2D) { check_against_all_pairs(random_points(600, 2, 1.0, 2), 2, 0.2); }

TEST(CellGrid, LatticeAtTheCutoff)
{
  // a simple cubic lattice whose spacing divides the cutoff: pairs at distances just below
  // the cutoff (the bonds' case, 2h = 3 dx) lie on the cell boundaries
  std::vector<double> x;
  for (int a = 0; a < 8; a++)
    for (int b = 0; b < 8; b++)
      for (int c = 0; c < 8; c++) x.insert(x.end(), {1e-3 * a, 1e-3 * b, 1e-3 * c});
  check_against_all_pairs(x, 3, 3e-3 * (1.0 + 1e-9));
  check_against_all_pairs(x, 3, 3e-3 * (1.0 - 1e-9));
}

TEST(CellGrid, SparseSetKeepsFewCells)
{
  // two clusters 1e12 cutoffs apart: the cells grow instead of filling the gap
  std::vector<double> x = random_points(50, 3, 1.0, 3);
  std::vector<double> far = random_points(50, 3, 1.0, 4);
  for (int i = 0; i < 50; i++) far[3 * i] += 1e12;
  x.insert(x.end(), far.begin(), far.end());
  check_against_all_pairs(x, 3, 0.5);
}

TEST(CellGrid, EmptyAndSingle)
{
  gpd::CellGrid grid;
  grid.build(nullptr, 0, 3, 1.0);
  const double p[3] = {0.0, 0.0, 0.0};
  int visits = 0;
  grid.for_each_near(p, [&](int) { visits++; });
  EXPECT_EQ(visits, 0);
  grid.build(p, 1, 3, 1.0);
  grid.for_each_near(p, [&](int j) { EXPECT_EQ(j, 0); visits++; });
  EXPECT_EQ(visits, 1);
}
