// Damage of a particle (doc/theory.rst eqs. 10c and 24): the kernel-weighted fraction of its
// bonds that are broken, weighted at the reference lengths,
//   D_i = sum_j (1 - w_ij) W(|X_ij|) / sum_j W(|X_ij|),
// over all bonds (the output D_i of fix gpd/damage, flaw bonds included) or over the bonds
// that no flaw cut (D_i^f, whose g_i = 1 - D_i^f degrades the stiffness: a flaw is a surface,
// which the corrected gradient already represents). Zero for a particle without bonds.
// A bond broken at the end of a step (bond_bits::kPending) is broken for the output D_i and
// still intact for g_i until the next step's forces (doc/fix_gpd_damage.rst, run boundaries).
#ifndef GPD_CORE_DAMAGE_INDEX_H
#define GPD_CORE_DAMAGE_INDEX_H

#include "bond_table.h"
#include "kernel.h"

#include <algorithm>

namespace gpd {

inline double broken_fraction(const BondTable &t, int i, const Kernel &W, bool flaw_bonds_count,
                              bool pending_count = false)
{
  double wsum = 0.0, wbroken = 0.0;
  for (int k = 0; k < t.bonds(i); k++) {
    if (!flaw_bonds_count && t.flaw(i, k)) continue;
    const double w = W.value(t.ref_length(i, k));
    wsum += w;
    if (!t.intact(i, k) || (pending_count && (t.bits_of(i, k) & bond_bits::kPending))) wbroken += w;
  }
  return wsum > 0.0 ? wbroken / wsum : 0.0;
}

// Stiffness factor g_i = 1 - D_i^f of the damaged elastic law (eq. 10c).
inline double stiffness_factor(const BondTable &t, int i, const Kernel &W)
{
  return std::max(0.0, 1.0 - broken_fraction(t, i, W, false));
}

}    // namespace gpd

#endif
