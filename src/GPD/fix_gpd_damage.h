/* -*- c++ -*- ----------------------------------------------------------
   GPD for LAMMPS: General Particle Dynamics for rock fracture (GPL-2.0).
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(gpd/damage,FixGPDDamage);
// clang-format on
#else

#ifndef LMP_FIX_GPD_DAMAGE_H
#define LMP_FIX_GPD_DAMAGE_H

#include "fix.h"

#include "hoek_brown.h"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace LAMMPS_NS {

// Hoek-Brown bond failure over the virtual bonds of pair gpd/bond (doc/fix_gpd_damage.rst).
class FixGPDDamage : public Fix {
 public:
  FixGPDDamage(class LAMMPS *, int, char **);
  ~FixGPDDamage() override;
  int setmask() override;
  void post_constructor() override;
  // broken bonds and flaw pairs so far (global): none means no contact candidates
  double broken_pairs() const { return nbroken[0] + nbroken[1] + nbroken[2]; }
  void init() override;
  void setup_pre_force(int) override;
  void pre_force(int) override {}
  void end_of_step() override;
  void post_force(int) override;
  double compute_vector(int) override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  void write_restart(FILE *) override;
  void restart(char *) override;
  double memory_usage() override;
  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;

 private:
  struct Flaw {
    double p[3], u[3], v[3];    // 2D: segment p -> p + u; 3D: rectangle p + s u + t v
  };
  struct Strength {
    gpd::HoekBrown hb;
    double sigma_t;
    double fracture_energy;    // G_f of the softening law
    double youngs;             // E, for the unloading stiffness of the cohesive law
  };
  // bonds whose mean gauge is below this fraction of lambda cannot fail (eq. 22e); the
  // margin covers round-off of the gauge bound
  static constexpr double SCREEN_MARGIN = 1.0 - 1e-9;

  std::vector<Flaw> flaws;
  bool weibull;
  double weibull_m;
  std::uint64_t weibull_seed;
  std::vector<std::array<double, 5>> override;    // per type: sigma_c, m_b, s, a, sigma_t; NaN: not given
  bool force_a;
  bool softening;        // law softening: cohesive forces on broken bonds
  double gf_override;    // G_f for every type; <= 0 when not given
  bool comm_area;        // forward comm carries the area weights (else the stresses)
  std::vector<double> area;    // a_i of local and ghost atoms (eq. 24b), work array
  bool cone_auto;
  double cone;           // half-angle of the planes a bond stands for, radians (eq. 22b)
  bool smooth;           // judge bonds by the kernel-averaged stress (eq. 21a)
  bool contact;          // add a frictionless fix gpd/friction on the broken bonds (contact_id)
  std::string contact_id;
  std::vector<double> smoothed;    // work array, 6 per local atom
  bool flaws_applied;

  std::vector<Strength> strength;    // per material of the pair
  class PairGPDBond *pair;
  class FixGPDBonds *bonds;

  double nbroken[3];    // tension, shear, flaw pairs (global, each bond once)
  int nmax;
  std::vector<double> gauge;    // failure gauge of local and ghost atoms, work array
  double **sigma;       // Cauchy stress of local and ghost atoms (Voigt), work array
  double *damage;       // per-atom D_i, migrates with the atoms (valid on every step)
  int ndamage;          // rows allocated in damage

  void apply_flaws();
  void evaluate();
  void update_damage();
  double automatic_cone();
  const Strength &bond_strength(int itype, int jtype) const;
  void grow_work();
};

}    // namespace LAMMPS_NS

#endif
#endif
