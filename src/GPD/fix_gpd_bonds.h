/* -*- c++ -*- ----------------------------------------------------------
   GPD for LAMMPS: General Particle Dynamics for rock fracture (GPL-2.0).
   Internal fix GPD_BONDS: the one owner of the virtual bonds and their state.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(GPD_BONDS,FixGPDBonds);
// clang-format on
#else

#ifndef LMP_FIX_GPD_BONDS_H
#define LMP_FIX_GPD_BONDS_H

#include "fix.h"

#include "bond_table.h"
#include "type_pair_table.h"

#include <string>
#include <vector>

namespace LAMMPS_NS {

// Per-atom virtual-bond store (doc/architecture.rst). It creates the bonds once (partner IDs,
// reference vectors X_ij that are exact negatives on the two sides, bond bits), moves them
// with their atoms, writes them to restart files, and keeps the columns its clients register:
// per-bond and per-atom doubles (e.g. the cohesive history, the correction matrix L_i) and
// per-atom flags. After every reneighbouring it looks up the local index of every partner, so
// the bond table (core/bond_table.h) is valid from post_neighbor to the next reneighbouring.
// It knows no pair or fix of the package: the pair configures it, clients register with it.
class FixGPDBonds : public Fix {
 public:
  FixGPDBonds(class LAMMPS *, int, char **);
  ~FixGPDBonds() override;

  // The store of this LAMMPS instance, created (ID and style GPD_BONDS, group all) on first use.
  static FixGPDBonds *instance(class LAMMPS *);
  static FixGPDBonds *find(class LAMMPS *);    // nullptr when there is none

  int setmask() override;
  void init() override;
  void setup_post_neighbor() override;
  void post_neighbor() override;
  void min_setup(int) override {}
  void min_post_neighbor() override { post_neighbor(); }

  void write_restart(FILE *) override;
  void restart(char *) override;
  void grow_arrays(int) override;
  void set_arrays(int) override;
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

  // ---- set-up by pair gpd/bond, before the bonds are created
  // bonds join particles of types a, b with bonded(a, b) != 0 closer than cutoff
  void configure(double cutoff, const gpd::TypePairTable<int> &bonded);

  // ---- registration of client columns (before the run that uses them). A name already in
  // the store (e.g. read from a restart file) binds to the existing column.
  int add_bond_column(const std::string &name, int width);
  int add_atom_column(const std::string &name, int width, double init);
  // a per-atom flag bit; on_change flags are set whenever a bond of the atom changes, when
  // the atom's bonds are created and when it is read from a restart file
  int add_atom_flag(const std::string &name, bool on_change);
  int find_column(const std::string &name) const;    // -1 if no client registered it
  // A per-bond column is all zeros until a client writes it: its storage is made on a rank
  // at the first writable_bond_column() there (or when an atom with non-zero values arrives),
  // so an intact body pays nothing for the face normals or cohesive states of its slots.
  double *bond_column(int id) const;    // value c of slot s at [s * width + c]; nullptr: all zero
  double *writable_bond_column(int id);
  double *atom_column(int id) const;    // value c of atom i at [i * width + c]

  // ---- the bonds
  bool created() const { return bonds_created; }
  gpd::BondTable table() const;         // local atoms; partner indices valid after post_neighbor
  int slots() const { return maxbond; }
  int topology_stamp() const { return stamp; }    // changes when partner indices may have changed
  int bonds_of(int i) const { return npartner[i]; }
  tagint partner_tag(int i, int k) const { return partner[i][k]; }
  const int *partner_indices() const { return index.data(); }    // per slot, gpd::encode_partner()
  int partner_index(int i, int k) const { return gpd::decode_partner(index[(size_t) i * maxbond + k]); }    // -1: not known
  // X_ij of bond k of local atom i (3 values, z = 0 in 2D) from the reference positions: false
  // if its partner is not known here
  bool reference_vector(int i, int k, double *X) const;
  double reference_length(int i, int k) const { return len[i][k]; }
  const double *reference_position(int i) const { return x0[i]; }    // local and ghost
  const double *reference_box() const { return prd0; }    // box lengths when the bonds were made
  int bond_bits(int i, int k) const { return bits[i][k]; }
  bool intact(int i, int k) const { return bits[i][k] & gpd::bond_bits::kIntact; }
  void set_bond_bits(int i, int k, int set, int clear) { bits[i][k] = (gpd::BondBits) ((bits[i][k] | set) & ~clear); }

  // Whether local or ghost atoms i, j were within the bond reach of each other in the reference
  // configuration (the predicate the bonds were created with; ghosts' reference positions as
  // last sent by communicate_reference()): pairs of bonded types that are not, never had a bond.
  bool within_bond_reach(int i, int j) const;

  // atoms with this flag (the pair's fragments) carry no stress of their own: an intact bond
  // of theirs whose partner is beyond the ghost cutoff is left out instead of an error
  void set_stressless_flag(int mask) { stressless_mask = mask; }

  bool flag(int i, int mask) const { return state[i] & mask; }
  void set_flag(int i, int mask) { state[i] |= mask; }
  void clear_flag(int i, int mask) { state[i] &= ~mask; }

  // Breaks the side of bond k stored with local atom i (each end breaks its own side from the
  // same data). The bond is counted once, by the end with the lower atom ID, in pending counts
  // that commit_breaks() adds up over the ranks. A deferred break (damage at the end of a step)
  // keeps the bond intact for the forces until the pair applies it, with
  // apply_deferred_breaks(), at the next step's force evaluation (not at a run's set-up), so
  // that the forces recomputed at the setup of a following run are those the step ended with
  // (a split or restarted run continues exactly).
  void break_bond(int i, int k, gpd::BreakReason why, bool deferred = false);
  // true on every rank when some rank has deferred breaks to apply (set by commit_breaks()
  // and init(), both collective; cleared by apply_deferred_breaks(), called on every rank)
  bool breaks_waiting() const { return deferred_anywhere; }
  void deferred_break_atoms(std::vector<int> &atoms) const;    // local atoms with deferred breaks
  void apply_deferred_breaks();
  // elastic energy the broken bonds took out of the solid (the pair measures it where it
  // applies deferred breaks; theory §3.6, eq. 24d): this rank's share, and the total (collective)
  void add_released_energy(double e) { released_local += e; }
  double released_energy() const;
  bool pending(int i, int k) const { return bits[i][k] & gpd::bond_bits::kPending; }
  void commit_breaks();    // collective
  double broken(gpd::BreakReason why) const { return nbroken[(int) why]; }
  double broken_total() const { return nbroken[0] + nbroken[1] + nbroken[2]; }

  // sends the reference positions of owned atoms to their ghosts
  void communicate_reference();

  // ---- contact on crack faces: the fix gpd/friction that fix gpd/damage adds when no other
  // handles them (the contact fix asks whether it is that one)
  void set_fallback_contact(const std::string &fix_id) { fallback_contact = fix_id; }
  const std::string &fallback_contact_id() const { return fallback_contact; }

 private:
  struct Column {
    std::string name;
    int width;
    bool per_bond;
    double init;
    double **data;
  };
  struct Flag {
    std::string name;
    int mask;
    bool on_change;
  };

  bool bonds_created;
  bool configured;
  double cutoff;
  gpd::TypePairTable<int> bonded;
  int grown;         // per-atom rows allocated so far (local + ghost: atom->nmax)
  int bond_grown;    // rows of the per-bond arrays: local atoms only (ghosts carry no bonds)
  int stamp;
  double prd0[3];    // box lengths when the bonds were created (periodic images)
  double nbroken[3], uncommitted[3];    // global counts by gpd::BreakReason, this rank's uncommitted ones
  bool any_deferred;                    // this rank has deferred breaks to apply
  bool deferred_anywhere = false;       // some rank has
  double deferred_uncommitted = 0.0;    // deferred breaks of this rank since commit_breaks()
  double released_local = 0.0;          // energy released by this rank's breaks (rank 0: + restart)
  std::vector<int> deferred_atoms;      // local atoms with deferred breaks, at deferred_stamp
  int deferred_stamp = -1;
  int stressless_mask = 0;
  std::string fallback_contact;

  int maxbond;    // slots per atom, the same on every rank
  int *npartner;
  tagint **partner;
  double **len;    // |X_ij| per slot (X_ij itself comes from the reference positions x0)
  gpd::BondBits **bits;    // gpd::bond_bits, one byte per slot
  int *state;      // flags
  double **x0;     // reference position (unwrapped, at bond creation), local + ghost
  std::vector<int> index;    // partner local index per slot of local atoms, gpd::encode_partner()
  std::vector<Column> columns;
  std::vector<Flag> flags;

  void create_bonds();
  void check_bonds();
  void check_new_atoms();
  void report_missing_partner(bool missing, tagint atom_id, tagint partner_id, bool at_setup);
  void build_index();
  void deactivate_slot(int i, int k);
  void resize_slots(int newmax);
  void ensure_bond_rows(int n);
  void allocate_column(Column &c, int nrows);
  int change_mask() const;
  int per_atom_values(int nbond) const;
  void make_bond_column(Column &c);
  int pack_atom(int i, double *buf) const;
  int unpack_atom(int i, const double *buf);
};

}    // namespace LAMMPS_NS

#endif
#endif
