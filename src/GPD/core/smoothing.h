// Kernel average of the particle stresses over the intact support (doc/theory.rst eq. 21a),
//   sigma_bar_i = (V_i W(0) sigma_i + sum_j V_j W(|X_ij|) sigma_j) / (V_i W(0) + sum_j V_j W(|X_ij|)),
// over the intact bonds whose partner is known and carries a stress: exact for a uniform
// stress, never taken across a crack.
#ifndef GPD_CORE_SMOOTHING_H
#define GPD_CORE_SMOOTHING_H

#include "bond_table.h"
#include "kernel.h"

namespace gpd {

// sigma: 6 values per particle (local and ghost); measure: kernel measure per particle;
// carries(j): whether particle j has a stress (a material); out: 6 values.
template <class Carries>
inline void smoothed_stress(const BondTable &t, const Kernel &W, const double *sigma, const double *measure, int i,
                            Carries carries, double out[6])
{
  double acc[6], wsum = W.value(0.0) * measure[i];
  for (int c = 0; c < 6; c++) acc[c] = wsum * sigma[6 * (std::size_t) i + c];
  for (int k = 0; k < t.bonds(i); k++) {
    if (!t.intact(i, k)) continue;
    const int j = t.partner_of(i, k);
    if (j < 0 || !carries(j)) continue;
    const double w = W.value(t.ref_length(i, k)) * measure[j];
    for (int c = 0; c < 6; c++) acc[c] += w * sigma[6 * (std::size_t) j + c];
    wsum += w;
  }
  for (int c = 0; c < 6; c++) out[c] = acc[c] / wsum;
}

}    // namespace gpd

#endif
