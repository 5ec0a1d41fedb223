/* -*- c++ -*- ----------------------------------------------------------
   GPD for LAMMPS: General Particle Dynamics for rock fracture (GPL-2.0).
------------------------------------------------------------------------- */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(gpd/bond,PairGPDBond);
// clang-format on
#else

#ifndef LMP_PAIR_GPD_BOND_H
#define LMP_PAIR_GPD_BOND_H

#include "pair.h"

#include "gpd_comm.h"

#include "bond_loops.h"
#include "material.h"
#include "solid_model.h"
#include "type_pair_table.h"

#include <memory>
#include <string>
#include <vector>

namespace LAMMPS_NS {

// Per-atom state of the solid after the last force evaluation, for the fixes and computes of
// the package: local and ghost atoms, except the stiffness factor (local atoms).
struct GPDSolidState {
  const gpd::SolidModel *model = nullptr;
  int dim = 0;
  // deformation gradient of local and ghost atoms as padded columns (gpd::kColumnBlock<D>
  // doubles per atom, as the bond loops read it): deformation<D>(i)
  const double *F = nullptr;
  template <int D> gpd::Mat<D> deformation(int i) const
  {
    return gpd::from_columns<D>(F + (size_t) gpd::kColumnBlock<D> * i);
  }
  const int *fragment = nullptr;       // 1: free fragment or no material (F = I, no stress)
  const int *thin = nullptr;           // 1: thin particle (bar or membrane, eqs. 6a-6c): F completed
  const double *stiffness = nullptr;   // g_i = 1 - D_i^f (eq. 10c)
  const double *measure = nullptr;     // kernel measure of eqs. 4-6 (area in 2D, volume in 3D)
  gpd::ActiveBonds rows;               // active bonds of the local atoms with g_ij (eq. 3)
  const double *correction = nullptr;  // L_i, rows of 9 (local atoms)
  bool valid = false;

  // Cauchy stress of the damaged law (eqs. 10, 10a), Voigt xx yy zz xy xz yz; zero for a
  // fragment. Local atoms.
  void cauchy_stress(int i, int type, double sigma[6]) const;
  // the Cauchy stresses of the local atoms (Voigt, rows of 6) as the pair computed them with
  // its forces, when a fix asked for them (PairGPDBond::request_cauchy_stress); else nullptr
  const double *sigma = nullptr;
  void deformation_gradient(int i, double F9[9]) const;    // row-major 3x3
  // F_i is that of its own full support: not a fragment, not thin (F of a thin particle is
  // completed in the directions its bonds do not span, and its rate is not)
  bool has_gradient(int i) const { return !fragment[i] && !(thin && thin[i]); }
};

// Elastic solid from corrected SPH over fixed virtual bonds (doc/pair_gpd_bond.rst). The
// class gathers atom data, runs the passes of core/corrected_sph.h with its solid model
// (core/solid_model.h), and scatters forces, energy and virial.
class PairGPDBond : public Pair {
 public:
  PairGPDBond(class LAMMPS *);
  ~PairGPDBond() override;

  // the gpd/bond pair style of this LAMMPS instance, nullptr if there is none
  static PairGPDBond *find(class LAMMPS *);

  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  double init_one(int, int) override;
  void setup() override;
  void write_restart(FILE *) override;
  void read_restart(FILE *) override;
  void write_restart_settings(FILE *) override;
  void read_restart_settings(FILE *) override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  void *extract(const char *, int &) override;
  double memory_usage() override;

  // the solid model (valid after init) and the state of the last force evaluation
  const gpd::SolidModel &model() const { return *solid; }
  bool has_model() const { return (bool) solid; }
  GPDSolidState state() const;
  // a fix that reads the Cauchy stresses at every step asks in its init() (after the pair's):
  // pass 2 then keeps them, from the same evaluation of the law as the forces (GPDSolidState::sigma)
  void request_cauchy_stress() { cauchy_wanted = true; }
  // the elastic energy released per bond broken, of each local atom that lost bonds at step
  // `step` (theory eq. 24e: law softening charges it to the bonds' cohesive budget); nullptr
  // when no breaks were applied at that step
  const double *release_per_break(bigint step) const
  {
    return step == release_step ? break_release.data() : nullptr;
  }

 protected:
  gpd::SolidSettings params;
  std::vector<gpd::Material> materials;    // the materials in use
  std::vector<int> material_index;         // per type: index into materials, -1 for NULL
  gpd::TypePairTable<int> bond_flags;      // pair_coeff I J none|bond
  std::unique_ptr<gpd::SolidModel> solid;

  class FixGPDBonds *bonds;
  int col_correction, col_stiffness;    // the store's per-atom columns L_i (9) and g_i
  int stale_mask, fragment_mask, thin_mask;    // the store's per-atom flags
  double dt_stable;
  bool state_ready;
  bool bonds_made;       // this pair has run with created bonds (unfix GPD_BONDS is then an error)
  bool masses_checked;   // the particle masses were compared with the spacing (first setup)
  double restart_h;      // h read from a restart file, 0 if none

  // per-atom work arrays (local + ghost)
  int nmax;
  int *fragment;       // 1 for free fragments and particles without material
  int *thin;           // 1 for thin particles (eqs. 6a-6c)
  int *no_hourglass;   // fragment or thin: no hourglass term on their bonds
  int *losing;         // 1 for atoms whose deferred breaks are applied at this step
  double *measure;     // kernel measure of each particle
  double **x0frame;    // reference position in the frame of x (its periodic image), for X_ij;
                       // gpd::kReferenceStride per atom, the fourth zero
  bool sending_frame = false;    // the forward communication sends x0frame, shifted as x
  GPDCommFields comm_fields;

  // rows of w_ij and k_ij over the bond slots of the local atoms (core/bond_loops.h), rebuilt when
  // local indices may have changed, and per particle when its bonds change
  int cache_stamp, cache_nlocal;
  std::vector<double> row_w;            // w_ij: g_ij = V_j gradW(X_ij) = w_ij X_ij
  std::vector<float> row_k;             // hourglass stiffness k_ij / t (single precision, t in the loops)
  std::vector<double> row_constants;    // s_i = sum_j g_ij (gpd::kRowConstants per particle)
  std::vector<double> particle_energy, particle_virial;    // per local particle, summed in order
  // Cauchy stresses of the local atoms from pass 2 (Voigt, 6 per atom), kept only when a fix
  // asked for them in its init(); `cauchy_ready`: computed with the current forces
  bool cauchy_wanted = false, cauchy_ready = false;
  std::vector<double> cauchy_local;
  // F_i and A_i of local and ghost atoms as padded columns (the only copy of each)
  std::vector<double> fcolumns, acolumns;
  // released energy (theory §3.6, eq. 24d): the local particles whose energy the applied breaks change,
  // their energy before the breaks, and whether a particle is one of them
  std::vector<int> break_atoms, release_set;
  std::vector<double> energy_before;
  std::vector<char> in_release;
  // per local atom: the bonds it loses at this step and the energy it released per bond lost
  std::vector<int> breaks_applied;
  std::vector<double> break_release;
  bigint release_step = -1;

  void allocate();
  void grow_work_arrays();
  template <int D> void rebuild_cache();
  void update_reference_frame();
  template <int D> void update_corrections();
  template <int D> void compute_dim();
  template <int D> void energy_before_breaks();
  template <int D> gpd::Mat<D> deformation_of(const gpd::ActiveBonds &a, int i);
  template <int D> void send_deformation(bool with_losing);
  template <int D> void size_deformation();
  template <int D> void store_deformation(int i, const gpd::Mat<D> &F);
  template <int D> gpd::Mat<D> load_deformation(int i) const;
  template <int D> void tally_virial();
  template <int D> static void add_virial(const double *W, double *vv);
  void sum_virial();
  template <int D> void build_row(const gpd::BondTable &t, int i);
  void resize_rows(int nlocal, int D);
  gpd::ActiveBonds rows() const;
  gpd::ActiveBondRows writable_rows();
  int threads() const;
  template <int D> const gpd::BondLoops<D> &bond_loops() const;
  gpd::BondLoops<2> loops2;    // the bond loops for this CPU (core/bond_loops.cpp)
  gpd::BondLoops<3> loops3;
  bool wide_vectors = true;    // pair_style keyword simd
  double mass_of(int i) const;
  void check_masses();
  std::string read_material_file(const std::string &file, std::string &where, std::string &text);
  [[noreturn]] void moved_too_far(int i, double speed);
  [[noreturn]] void inverted_particle(int i, double J, bool inverted);
};

}    // namespace LAMMPS_NS

#endif
#endif
