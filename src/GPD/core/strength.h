// Strength of a bond (doc/theory.rst §3.1, §3.3): the Hoek-Brown parameters and tension
// cut-off of a particle type, from its material and the overrides of fix gpd/damage, and the
// rule that picks one strength for a bond between two types.
#ifndef GPD_CORE_STRENGTH_H
#define GPD_CORE_STRENGTH_H

#include "hoek_brown.h"
#include "material.h"

#include <string>

namespace gpd {

// Values given with fix gpd/damage keywords; NaN where not given.
struct StrengthOverrides {
  double sigma_c, m_b, s, a, sigma_t;
  StrengthOverrides();
};

struct Strength {
  HoekBrown hb;
  double sigma_t = 0.0;            // tension cut-off used (tension positive)
  double sigma_t_given = 0.0;      // the cut-off before the cap at the Hoek-Brown tip
  bool capped = false;             // sigma_t_given was above the tip and the tip is used
  double fracture_energy = 0.0;    // G_f of the softening law (<= 0: none)
  double youngs = 0.0;             // E, for the unloading stiffness of the cohesive law
};

struct StrengthOptions {
  bool any_a = false;              // force_a yes: a in (0, 1)
  double fracture_energy = 0.0;    // G_f for every type (> 0 overrides the material's)
  bool need_fracture_energy = false;    // law softening
};

// What is wrong with a strength, for the caller to phrase "<subject> of type T <predicate>".
struct StrengthProblem {
  std::string subject, predicate;
  bool ok() const { return subject.empty(); }
};

// The validated strength of a type. sigma_t: the override, else the material's, else the
// Hoek-Brown estimate s sigma_c / m_b; a cut-off above the tip of the envelope is lowered
// to it (decisions.rst, "tension cut-off").
StrengthProblem make_strength(const Material &m, const StrengthOverrides &ov, const StrengthOptions &opt, Strength &out);

// The strength of a bond between types ti and tj: that of the weaker material (smaller
// sigma_c); equal sigma_c is broken by the lower type index, so both ends pick the same.
inline const Strength &bond_strength(const Strength &si, int ti, const Strength &sj, int tj)
{
  const Strength &lo = ti <= tj ? si : sj, &hi = ti <= tj ? sj : si;
  return lo.hb.sigma_c <= hi.hb.sigma_c ? lo : hi;
}

}    // namespace gpd

#endif
