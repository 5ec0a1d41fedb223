/* -*- c++ -*- ----------------------------------------------------------
   GPD for LAMMPS: General Particle Dynamics for rock fracture (GPL-2.0).
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(gpd/friction,FixGPDFriction);
// clang-format on
#else

#ifndef LMP_FIX_GPD_FRICTION_H
#define LMP_FIX_GPD_FRICTION_H

#include "fix.h"

#include "gpd_comm.h"

#include "contact.h"
#include "type_pair_table.h"

#include <string>
#include <vector>

namespace LAMMPS_NS {

// Contact and static/kinetic friction on broken bonds, flaw pairs and between bodies
// (doc/fix_gpd_friction.rst, theory §4).
class FixGPDFriction : public Fix {
 public:
  FixGPDFriction(class LAMMPS *, int, char **);
  ~FixGPDFriction() override;
  int setmask() override;
  void init() override;
  void init_list(int, class NeighList *) override;
  void setup(int) override;
  void post_force(int) override;
  double compute_vector(int) override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  void write_restart(FILE *) override;
  void restart(char *) override;
  double memory_usage() override;

 private:
  struct TypeCoeff {
    int ilo, ihi, jlo, jhi;
    double mu_k, mu_s;
  };
  gpd::FrictionLaw law;                 // global coefficients, weakening and overlap rate
  std::vector<TypeCoeff> type_coeffs;   // the 'types' keywords, in order
  gpd::TypePairTable<gpd::FrictionLaw> laws;    // the law of each type pair
  double contact_distance;    // for body pairs; <= 0 until init (default: lattice spacing)
  gpd::TypePairTable<int> body_pair;    // 1 for type pairs in contact as bodies
  std::vector<int> body_type;           // per type: 1 for types in a body pair
  bool use_bodies;
  int prescribed_bit;    // group whose motion is imposed (platens, a fixed slope): infinite mass

  class PairGPDBond *pair;
  class FixGPDBonds *bonds;
  class NeighList *list;    // full list: perpetual with bodies, else occasional (built once cracks exist)
  bigint list_built;        // the neighbour build the never-bonded candidates are from
  bool fragments;           // never-bonded contacts are searched this step
  std::vector<int> near_first, near;    // never-bonded candidates of each local atom (CSR)

  int nmax;         // rows of fcontact
  int nmax_work;    // rows of the work arrays (allocated at the first step with contacts)
  double **vf;          // predicted velocity v + dt f / m of local and ghost atoms (D values)
  double **normal;      // outward surface normal of body particles (zero inside a body), sharpness
  double *mass_of;      // mass of local and ghost atoms
  double *ncontact;     // number of contacts of local and ghost atoms (sharing)
  double **fcontact;    // per-atom contact force (output)
  double **fdot;        // predicted rate of the deformation gradient (rows of 9), then the
                        // surface vector s_i (3) of the particles with a broken bond
  int col_face;         // the bond store's column of crack-face reference normals, -1 if none
  int col_force;        // the bond store's column of the last step's contact forces
  bigint forces_step;   // the step whose contact forces that column holds, -1 if none
  std::vector<int> candidates;    // body contacts of one particle, in the order of their IDs
  GPDCommFields comm_fields;
  bool fallback;    // the frictionless contact fix gpd/damage adds (the bond store says so)
  bool idle;        // the fallback while another gpd/friction fix handles the faces

  struct WorkPair {
    int i, j;        // local i, local or ghost j, counted once (tag i < tag j)
    double ft[3];    // tangential contact force on j
  };
  std::vector<WorkPair> work_pairs;    // this step's contacts, for the frictional work
  double work;          // frictional work dissipated (all steps)
  double contact_work = 0.0;    // work of the contact forces on the particles (all steps, eq. 27b)
  double nstick, nslip; // contacts sticking / slipping at the last step (each pair once)

  void grow();
  void grow_work();
  template <int D> void surface_normals();
  template <int D> void face_rates();
  void never_bonded_candidates();
  template <int D> void apply(int pass, double &dwork, double &dstick, double &dslip);
};

}    // namespace LAMMPS_NS

#endif
#endif
