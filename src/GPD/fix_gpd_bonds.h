/* -*- c++ -*- ----------------------------------------------------------
   GPD for LAMMPS: General Particle Dynamics for rock fracture (GPL-2.0).
   Internal fix holding the virtual bonds of pair_style gpd/bond.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(GPD_BONDS,FixGPDBonds);
// clang-format on
#else

#ifndef LMP_FIX_GPD_BONDS_H
#define LMP_FIX_GPD_BONDS_H

#include "fix.h"

namespace LAMMPS_NS {

// Per-atom virtual-bond store: partner tags, reference vectors X_ij (exact negatives on the
// two sides), integrity omega_ij = 1 - d_ij, and the correction matrix L_i with its state.
// The arrays migrate with atoms, survive sorting and go into restart files, so a damage or
// friction fix can walk and break bonds without ever rebuilding them (doc/theory.rst §2.1).
class FixGPDBonds : public Fix {
 public:
  enum StateBits { CORRECTION_STALE = 1, FRAGMENT = 2 };
  enum BondBits { BROKEN_TENSION = 1, BROKEN_SHEAR = 2, FLAW = 4, COHESIVE = 8 };

  FixGPDBonds(class LAMMPS *, int, char **);
  ~FixGPDBonds() override;
  int setmask() override;
  void init() override;
  void init_list(int, class NeighList *) override;
  void setup_post_neighbor() override;
  void post_neighbor() override;
  void min_setup(int) override {}
  void min_post_neighbor() override { post_neighbor(); }

  void write_restart(FILE *) override;
  void restart(char *) override;

  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override;
  int maxsize_restart() override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  double memory_usage() override;

  // Marks bond k of local atom i as changed (damage): L_i is recomputed before next use.
  void mark_changed(int i) { state[i] |= CORRECTION_STALE; }
  bool created() const { return bonds_created; }

  // bond data, indexed [local atom][bond slot < npartner[i]]
  int maxbond;          // slots per atom, the same on every rank
  int *npartner;
  tagint **partner;
  double **ref;         // X_ij, 3 values per slot (z = 0 in 2D)
  double **omega;       // integrity, 1 intact, 0 broken
  int **bondbits;       // BondBits: how the bond broke, or that it crosses a flaw
  double **cohesive;    // per slot: length at break, largest opening since (COHESIVE bonds)
  double **lcorr;       // L_i, row-major 3x3 (upper-left DxD used in 2D)
  double *stiffness;    // g_i = 1 - D_i^f, stiffness factor from fracture damage (eq. 10c)
  int *state;           // StateBits
  int topology_stamp;   // incremented when local indices of partners may have changed
  double **x0;          // reference position (unwrapped, at bond creation), local + ghost

  // sends x0 of owned atoms to their ghosts (x0 of ghosts is only valid after this call)
  void communicate_reference();

 private:
  bool bonds_created;
  class NeighList *list;
  int grown;           // rows allocated so far

  double prd0[3];       // box lengths when the bonds were created (periodic images)

  void create_bonds();
  void check_bonds();
  void resize_slots(int newmax);
  int per_atom_values() const { return 2 + 3 + 8 * maxbond + 9 + 1; }
  int pack_atom(int i, double *buf) const;
  int unpack_atom(int i, const double *buf);
};

}    // namespace LAMMPS_NS

#endif
#endif
