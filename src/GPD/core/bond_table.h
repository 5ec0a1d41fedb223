// The virtual bonds of the local particles as a non-owning view (doc/theory.rst §2.1,
// doc/architecture.rst). The bond store of the LAMMPS side owns the arrays; the physics in
// core/ reads them through this view, so the same functions run in the package and in the
// unit tests. Slot s = i * slots + k holds bond k of particle i.
#ifndef GPD_CORE_BOND_TABLE_H
#define GPD_CORE_BOND_TABLE_H

#include "geometry.h"
#include "types.h"

#include <cmath>
#include <cstddef>
#include <cstdint>

namespace gpd {

// Bits of a bond (one byte per bond: BondBits). A bond is intact until it breaks; a broken
// bond keeps how it broke, and a bond cut by a pre-existing flaw is created broken with kFlaw.
typedef std::uint8_t BondBits;
namespace bond_bits {
constexpr int kIntact = 1;
constexpr int kBrokenTension = 2;
constexpr int kBrokenShear = 4;
constexpr int kFlaw = 8;
constexpr int kCohesive = 16;    // broken, still carrying a cohesive traction (law softening)
constexpr int kPending = 32;     // broken at the end of a step, still intact for the forces until
                                 // the next step's force evaluation (exact continuation of runs)
constexpr int kUncharged = 64;   // cohesive, the energy its break released not yet charged to it
}    // namespace bond_bits

enum class BreakReason { Tension, Shear, Flaw };

inline int break_bits(BreakReason why)
{
  return why == BreakReason::Tension ? bond_bits::kBrokenTension
      : why == BreakReason::Shear    ? bond_bits::kBrokenShear
                                     : bond_bits::kFlaw;
}

// The partner index of a bond slot as the bond store keeps it: the local or ghost index j of
// the partner's image for an active bond (intact, partner known), -2 - j for a bond that is
// not intact and whose partner is known, -1 when the partner is not known. The bond loops
// read the slots with the sign as the test of activity (no bits, no row of their own).
inline int encode_partner(int j, bool active)
{
  return j < 0 ? -1 : active ? j : -2 - j;
}
inline int decode_partner(int p)
{
  return p >= -1 ? p : -2 - p;
}

// Length of a reference bond vector (3 components, z = 0 in 2D).
inline double reference_length(const double *X)
{
  return std::sqrt(X[0] * X[0] + X[1] * X[1] + X[2] * X[2]);
}

struct BondTable {
  int slots = 0;                   // bond slots per particle (the same for all)
  int dim = 3;                     // X_ij has dim components, z = 0 in 2D
  const int *count = nullptr;      // number of bonds of particle i
  const int *partner = nullptr;    // per slot: encode_partner() of the partner image's index (local or ghost)
  const double *length = nullptr;  // per slot: |X_ij|, the reference length
  const double *x0 = nullptr;      // per particle (local and ghost): reference position, 3 values, unwrapped
  double period[3] = {0.0, 0.0, 0.0};    // box length of each periodic direction at bond creation, 0: not periodic
  const BondBits *bits = nullptr;  // per slot: bond_bits

  std::size_t slot(int i, int k) const { return (std::size_t) i * slots + k; }
  int bonds(int i) const { return count[i]; }
  int partner_of(int i, int k) const { return decode_partner(partner[slot(i, k)]); }    // -1 if unknown
  int bits_of(int i, int k) const { return bits[slot(i, k)]; }
  bool intact(int i, int k) const { return bits[slot(i, k)] & bond_bits::kIntact; }
  bool flaw(int i, int k) const { return bits[slot(i, k)] & bond_bits::kFlaw; }
  // X_ij of a bond whose partner is known (3 values, z = 0 in 2D): the minimum image of the
  // difference of the reference positions, as the bond was created (exact negatives on the
  // two sides; the same bits as when it was made)
  Vec<3> X(int i, int k) const
  {
    const double *a = x0 + 3 * (std::size_t) i, *b = x0 + 3 * (std::size_t) partner_of(i, k);
    Vec<3> e = Vec<3>::Zero();
    for (int d = 0; d < dim; d++) {
      e[d] = b[d] - a[d];
      if (period[d] > 0.0) e[d] = minimum_image_component(e[d], period[d]);
    }
    return e;
  }
  template <int D> Vec<D> X_vec(int i, int k) const { return X(i, k).template head<D>(); }
  double ref_length(int i, int k) const { return length[slot(i, k)]; }
  // an intact bond whose partner is known: it enters the sums of the solid
  bool active(int i, int k) const { return partner[slot(i, k)] >= 0; }
};

}    // namespace gpd

#endif
