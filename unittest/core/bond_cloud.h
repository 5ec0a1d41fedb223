// Test helper: a cloud of particles with all pairs closer than 2h bonded, stored as the bond
// store stores them, and its bond table (core/bond_table.h) with the partners' indices equal
// to their positions in the cloud (no ghosts). Bonds can be broken by a predicate.
#ifndef GPD_TEST_BOND_CLOUD_H
#define GPD_TEST_BOND_CLOUD_H

#include "bond_table.h"
#include "corrected_sph.h"
#include "kernel.h"

#include <algorithm>
#include <functional>
#include <vector>

namespace gpd_test {

template <int D> struct BondCloud {
  std::vector<gpd::Vec<D>> X;     // reference positions
  std::vector<double> measure;    // kernel measures V_i
  int slots = 0;
  std::vector<int> count, partner;
  std::vector<gpd::BondBits> bits;
  std::vector<double> ref, length, x0, g;    // ref: X_ij per slot, 3 values (for the tests)

  // broken(i, j): the bond i-j is created broken (symmetric predicate expected)
  BondCloud(const std::vector<gpd::Vec<D>> &pts, const std::vector<double> &V, const gpd::Kernel &W,
            std::function<bool(int, int)> broken = nullptr) :
      X(pts), measure(V)
  {
    const int n = (int) X.size();
    std::vector<std::vector<int>> nb(n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        if (j != i && (X[j] - X[i]).norm() < W.support()) nb[i].push_back(j);
    for (const auto &v : nb) slots = std::max(slots, (int) v.size());
    count.assign(n, 0);
    partner.assign((size_t) n * slots, -1);
    bits.assign((size_t) n * slots, 0);
    ref.assign((size_t) n * slots * 3, 0.0);
    length.assign((size_t) n * slots, 0.0);
    x0.assign((size_t) n * 3, 0.0);
    for (int i = 0; i < n; ++i)
      for (int d = 0; d < D; ++d) x0[3 * i + d] = X[i][d];
    g.assign((size_t) n * slots * D, 0.0);
    for (int i = 0; i < n; ++i) {
      count[i] = (int) nb[i].size();
      for (int k = 0; k < count[i]; ++k) {
        const int j = nb[i][k];
        const size_t s = (size_t) i * slots + k;
        const bool is_broken = broken && broken(i, j);
        partner[s] = gpd::encode_partner(j, !is_broken);    // as the bond store keeps it
        bits[s] = is_broken ? gpd::bond_bits::kBrokenTension : gpd::bond_bits::kIntact;
        for (int d = 0; d < D; ++d) ref[3 * s + d] = X[j][d] - X[i][d];
        length[s] = gpd::reference_length(&ref[3 * s]);
        gpd::kernel_gradient_weighted<D>(W, V[j], &ref[3 * s], gpd::reference_length(&ref[3 * s]), &g[D * s]);
      }
    }
  }

  gpd::BondTable table() const
  {
    gpd::BondTable t;
    t.slots = slots;
    t.count = count.data();
    t.partner = partner.data();
    t.dim = D;
    t.length = length.data();
    t.x0 = x0.data();
    t.bits = bits.data();
    return t;
  }

  // positions x = A X + b, 3 values per particle
  std::vector<double> mapped(const gpd::Mat<D> &A, const gpd::Vec<D> &b) const
  {
    std::vector<double> x(3 * X.size(), 0.0);
    for (size_t i = 0; i < X.size(); ++i) {
      const gpd::Vec<D> y = A * X[i] + b;
      for (int d = 0; d < D; ++d) x[3 * i + d] = y[d];
    }
    return x;
  }
};

}    // namespace gpd_test

#endif
