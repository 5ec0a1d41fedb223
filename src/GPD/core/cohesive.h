// Cohesive traction of a broken bond under law softening (doc/theory.rst §3.5, eqs. 24a-24c, 24e).
// A bond broken at its tensile strength sigma_b = lambda sigma_t carries the central force
// A_ij t(w) while it opens, w = |x_ij| - r_b (r_b: its length at the break): t falls linearly
// to zero at w_c = kappa 2 G_f / sigma_b and unloads towards the origin, never stiffer than
// the bond was elastically (w_e = sigma_b r_b / E). The elastic energy the break itself
// released is part of the bond's fracture energy: it shortens w_c (eq. 24e).
#ifndef GPD_CORE_COHESIVE_H
#define GPD_CORE_COHESIVE_H

#include <algorithm>
#include <cmath>

namespace gpd {

// kappa = 1 / (d <|cos theta|>): pi/4 in 2D, 2/3 in 3D (eq. 24c).
inline double cohesive_kappa(int dim)
{
  return dim == 2 ? 0.25 * M_PI : 2.0 / 3.0;
}

// Crack-area share of a particle, a_i = 2 d V_i / sum_k |X_ik| (eq. 24b): the bonds crossing a
// plane then carry sigma_b per unit area at onset. Zero without bonds.
inline double crack_area_share(int dim, double volume, double sum_reference_lengths)
{
  return sum_reference_lengths > 0.0 ? 2.0 * dim * volume / sum_reference_lengths : 0.0;
}

// The history of one cohesive bond: its length at the break, its largest opening so far and
// the elastic energy its break released (eq. 24e).
struct CohesiveState {
  double r_break = 0.0;
  double w_max = 0.0;
  double released = 0.0;
};

struct CohesiveLaw {
  double sigma_b = 0.0;    // the bond's tensile strength
  double w_c = 0.0;        // critical opening
  double youngs = 0.0;     // E of the weaker material

  CohesiveLaw(double sigma_t, double lambda, double fracture_energy, double E, int dim) :
      sigma_b(lambda * sigma_t), w_c(cohesive_kappa(dim) * 2.0 * fracture_energy / sigma_b), youngs(E)
  {
  }

  // Critical opening of a bond of crack-area weight `area` whose break released the elastic
  // energy st.released (eq. 24e): the bond's share of G_f, area sigma_b w_c / 2, less what the
  // break already dissipated; 0 when the break released all of it.
  double critical_opening(const CohesiveState &st, double area) const
  {
    if (!(area > 0.0)) return w_c;
    return std::max(0.0, w_c - 2.0 * st.released / (area * sigma_b));
  }

  // Traction at the current length r (eq. 24a) for a bond of crack-area weight `area`, updating
  // the history; fully_open is set when the largest opening has reached the critical opening
  // (a free crack face from then on, no traction).
  double traction(double r, CohesiveState &st, double area, bool &fully_open) const
  {
    const double wc = critical_opening(st, area);
    const double w = r - st.r_break;
    double t = 0.0;
    if (w >= st.w_max) {
      t = wc > 0.0 ? sigma_b * std::max(0.0, 1.0 - w / wc) : 0.0;
      st.w_max = w;
    } else if (w > 0.0) {
      const double w_e = sigma_b * st.r_break / youngs;
      t = sigma_b * (1.0 - st.w_max / wc) * w / std::max(st.w_max, w_e);
    }
    fully_open = st.w_max >= wc;
    return fully_open ? 0.0 : t;
  }
};

}    // namespace gpd

#endif
