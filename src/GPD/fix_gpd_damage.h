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

#include "gpd_comm.h"

#include "bond_table.h"
#include "failure.h"
#include "flaw.h"
#include "heterogeneity.h"
#include "strength.h"
#include "types.h"

#include <string>
#include <vector>

namespace LAMMPS_NS {

// Hoek-Brown bond failure over the virtual bonds of pair gpd/bond (doc/fix_gpd_damage.rst).
// It judges the bonds with the criterion of core/failure.h, breaks them through the bond
// store, applies the cohesive law of core/cohesive.h (law softening) and reports D_i.
class FixGPDDamage : public Fix {
 public:
  FixGPDDamage(class LAMMPS *, int, char **);
  ~FixGPDDamage() override;
  int setmask() override;
  void post_constructor() override;
  void init() override;
  void setup_pre_force(int) override;
  void pre_force(int) override {}
  void setup(int) override;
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
  // bonds whose mean gauge is below this fraction of lambda cannot fail (eq. 22e); the
  // margin covers round-off of the gauge bound
  static constexpr double SCREEN_MARGIN = 1.0 - 1e-9;
  // a particle closer to a flaw than this fraction of h lies on it (core/flaw.h)
  static constexpr double ON_FLAW = 1e-6;

  std::vector<gpd::Flaw> flaws;
  gpd::StrengthHeterogeneity heterogeneity;
  std::vector<gpd::StrengthOverrides> overrides;    // per type
  gpd::StrengthOptions options;
  bool softening;        // law softening: cohesive forces on broken bonds
  bool cone_auto;
  double cone;           // half-angle of the planes a bond stands for, radians (eq. 22b)
  bool smooth;           // judge bonds by the kernel-averaged stress (eq. 21a)
  bool contact;          // add a frictionless fix gpd/friction for the crack faces (contact_id)
  bool screen;           // skip whole particles whose bonds all pass the gauge screen
  std::string contact_id;
  bool flaws_applied;

  std::vector<gpd::Strength> strength;    // per type
  std::vector<gpd::GaugeConstants> gauge_terms;    // per type, of strength (eq. 22e)
  class PairGPDBond *pair;
  class FixGPDBonds *bonds;
  int col_cohesive;     // the store's per-bond column: length at break, largest opening
  int col_release;      // ... and the elastic energy the bond's break released (eq. 24e)
  int col_face;         // the store's per-bond column: reference normal of the crack face (3)
  int damage_stale;     // the store's flag: D_i must be recomputed

  int nmax;
  double **sigma;                 // Cauchy stress of local and ghost atoms (Voigt), work array
  std::vector<double> smoothed;   // work array, 6 per local atom
  std::vector<double> gauge;      // failure gauge of local and ghost atoms, work array
  std::vector<double> bound;      // upper bound of the gauge of local and ghost atoms, work array
  std::vector<double> area;       // crack-area share of local and ghost atoms (eq. 24b)
  std::vector<double> release_share;    // energy released per bond lost, local and ghost atoms (eq. 24e)
  double cohesive_work_local = 0.0;    // work done on the cohesive law by this rank's bonds
  bool in_setup = false;
  GPDCommFields comm_fields;
  double *damage;       // per-atom D_i (eq. 24), migrates with the atoms; ghost rows: break_bridges
  int ndamage;          // rows allocated in damage, lambda_min and mixed
  // screen yes: per atom the smallest strength factor of its bonds (computed once, when the
  // bonds exist) and 1 if a partner has another type with a material (such bonds are never
  // screened; at each run's set-up); both migrate with the atoms, 0 and 1 (skip nothing) for
  // an atom not yet seen
  double *lambda_min;
  double *mixed;
  bool lambda_ready;

  void apply_flaws();
  void evaluate();
  void update_damage();
  void break_bridges(const struct GPDSolidState &solid);
  template <int D> void break_bridges(const struct GPDSolidState &solid);
  void start_cohesive(const gpd::BondTable &t, int i, int k, double r);
  void screen_bounds();
  bool quiet_step(const struct GPDSolidState &solid);
  double gauge_bound(int type, const double *voigt) const;
  void set_face_normal(const struct GPDSolidState &solid, int i, int j, size_t slot, const gpd::Vec3 &m);
  double automatic_cone();
  void grow_work();
};

}    // namespace LAMMPS_NS

#endif
#endif
