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

#include "elastic.h"
#include "kernel.h"
#include "material.h"

#include <memory>
#include <string>
#include <vector>

namespace LAMMPS_NS {

// Elastic solid from corrected SPH over fixed virtual bonds (doc/pair_gpd_bond.rst). The
// class gathers atom data, calls the physics in core/, and scatters forces and energy.
class PairGPDBond : public Pair {
 public:
  PairGPDBond(class LAMMPS *);
  ~PairGPDBond() override;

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

  // queried by the bond store and by fixes/computes of the package
  double bond_cutoff() const { return 2.0 * h; }
  bool has_material(int itype) const { return material_index[itype] >= 0; }
  bool bonded(int itype, int jtype) const;
  const gpd::Material *material_of_type(int itype) const;
  class FixGPDBonds *bond_store() const { return bonds; }

  // per-atom state of the last force evaluation (local atoms)
  bool state_valid() const { return state_ready; }
  void deformation_gradient(int i, double F[9]) const;    // row-major 3x3
  void cauchy_stress(int i, double sigma[6]) const;    // xx yy zz xy xz yz, damaged law (eq. 10a)
  double reference_volume(int i) const;
  double kernel_measure(int i) const { return particle_volume(i); }    // V_i of the kernel sums
  int intact_bonds(int i) const;
  bool is_fragment(int i) const;
  double stable_timestep() const { return dt_stable; }
  // local index of the partner image of bond k of local atom i, valid after this step's
  // force evaluation; -1 when the partner is not known
  int partner_index(int i, int k) const { return bond_j[(size_t) i * cache_slots + k]; }
  double kernel_value(double r) const { return kernel->value(r); }

 protected:
  // settings
  double h;
  gpd::KernelType kernel_type;
  gpd::PlaneMode plane_mode;
  double thickness;
  double c_hourglass;
  double alpha_viscosity;
  double dt_safety;
  std::unique_ptr<gpd::Kernel> kernel;

  // materials: material_index[type] into materials, -1 for NULL types
  std::vector<gpd::Material> materials;
  std::vector<int> material_index;
  std::vector<gpd::ElasticConstants> elastic;    // per material
  std::vector<double> wave_speed;                 // per material: c_p of the in-plane law
  int **bond_flag;                                // [itype][jtype] 1 if bonded

  class FixGPDBonds *bonds;
  double dt_stable;
  bool state_ready;

  // per-atom work arrays (local + ghost)
  int nmax;
  double **defgrad;     // F_i, DxD row-major (+1 slot: fragment flag) for communication
  double **astress;     // A_i = (P_i + P_hg,i) L_i, DxD row-major
  double *volume;       // V_i = m_i / rho
  int comm_mode;        // which array forward comm carries

  // per-bond cache, rebuilt when partners' local indices may have changed
  int cache_stamp;
  int cache_nlocal, cache_slots;
  std::vector<int> bond_j;          // local index of the partner image, -1 if broken/absent
  std::vector<double> bond_g;       // g_ij = V_j gradW(X_ij), D per slot
  std::vector<double> bond_k;       // hourglass stiffness k_ij

  void allocate();
  void grow_work_arrays();
  void rebuild_cache(int dim);
  template <int D> void compute_dim(int eflag, int vflag);
  template <int D> void update_corrections();
  template <int D> void tally_bond_virial(int i, const gpd::Vec<D> &xij, const gpd::Vec<D> &fij);
  double particle_volume(int i) const;
  double thickness_factor() const;    // t in 2D, 1 in 3D
};

}    // namespace LAMMPS_NS

#endif
#endif
