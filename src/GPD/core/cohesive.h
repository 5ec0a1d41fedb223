// Cohesive traction of a broken bond under law softening (doc/theory.rst §3.5, eqs. 24a-24c).
// A bond broken at its tensile strength sigma_b = lambda sigma_t carries the central force
// A_ij t(w) while it opens, w = |x_ij| - r_b (r_b: its length at the break): t falls linearly
// to zero at w_c = kappa 2 G_f / sigma_b and unloads towards the origin, never stiffer than
// the bond was elastically (w_e = sigma_b r_b / E).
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

// The history of one cohesive bond: its length at the break and its largest opening so far.
struct CohesiveState {
  double r_break = 0.0;
  double w_max = 0.0;
};

struct CohesiveLaw {
  double sigma_b = 0.0;    // the bond's tensile strength
  double w_c = 0.0;        // critical opening
  double youngs = 0.0;     // E of the weaker material

  CohesiveLaw(double sigma_t, double lambda, double fracture_energy, double E, int dim) :
      sigma_b(lambda * sigma_t), w_c(cohesive_kappa(dim) * 2.0 * fracture_energy / sigma_b), youngs(E)
  {
  }

  // Traction at the current length r (eq. 24a), updating the history; fully_open is set when
  // the largest opening has reached w_c (a free crack face from then on, no traction).
  double traction(double r, CohesiveState &st, bool &fully_open) const
  {
    const double w = r - st.r_break;
    double t = 0.0;
    if (w >= st.w_max) {
      t = sigma_b * std::max(0.0, 1.0 - w / w_c);
      st.w_max = w;
    } else if (w > 0.0) {
      const double w_e = sigma_b * st.r_break / youngs;
      t = sigma_b * (1.0 - st.w_max / w_c) * w / std::max(st.w_max, w_e);
    }
    fully_open = st.w_max >= w_c;
    return fully_open ? 0.0 : t;
  }
};

}    // namespace gpd

#endif
