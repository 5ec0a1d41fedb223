/* ----------------------------------------------------------------------
   GPD for LAMMPS: General Particle Dynamics for rock fracture (GPL-2.0).
------------------------------------------------------------------------- */

#include "fix_gpd_bonds.h"

#include "cell_grid.h"
#include "geometry.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "memory.h"
#include "modify.h"
#include "update.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <utility>
#include <vector>

using namespace LAMMPS_NS;
using namespace FixConst;

namespace {
constexpr const char *STORE_ID = "GPD_BONDS";
// restart layout version: refuse files of another layout with a message
constexpr double RESTART_VERSION = 4.0;    // 3: + the released energy; 4: bond lengths, not vectors
// state bit of the atoms the store has seen: set when the bonds are made and for atoms read
// from a restart file; an atom without it appeared after the bonds were made (client flags
// use bits 0..29)
constexpr int SEEN_BIT = 1 << 30;
}    // namespace

FixGPDBonds::FixGPDBonds(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), bonds_created(false), configured(false), cutoff(0.0), grown(0), bond_grown(0), stamp(0),
    prd0{0.0, 0.0, 0.0}, nbroken{0.0, 0.0, 0.0}, uncommitted{0.0, 0.0, 0.0}, any_deferred(false), maxbond(0), npartner(nullptr),
    partner(nullptr), len(nullptr), bits(nullptr), state(nullptr), x0(nullptr)
{
  if (narg != 3 || strcmp(arg[0], STORE_ID) != 0)
    error->all(FLERR, "Fix {} is created by pair_style gpd/bond; do not define it in an input", style);

  restart_global = 1;
  restart_peratom = 1;
  create_attribute = 1;    // set_arrays: atoms created later start without bonds
  maxexchange_dynamic = 1;
  comm_forward = 3;

  FixGPDBonds::grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
  maxexchange = per_atom_values(maxbond);
}

FixGPDBonds::~FixGPDBonds()
{
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
  memory->destroy(npartner);
  memory->destroy(partner);
  memory->destroy(len);
  memory->destroy(bits);
  memory->destroy(state);
  memory->destroy(x0);
  for (Column &c : columns) memory->destroy(c.data);
}

FixGPDBonds *FixGPDBonds::find(LAMMPS *lmp)
{
  return dynamic_cast<FixGPDBonds *>(lmp->modify->get_fix_by_id(STORE_ID));
}

FixGPDBonds *FixGPDBonds::instance(LAMMPS *lmp)
{
  FixGPDBonds *store = find(lmp);
  if (!store) store = dynamic_cast<FixGPDBonds *>(lmp->modify->add_fix(fmt::format("{0} all {0}", STORE_ID)));
  if (!store) lmp->error->all(FLERR, "GPD: could not create the bond store fix {}", STORE_ID);
  return store;
}

int FixGPDBonds::setmask()
{
  // deferred breaks are applied by the pair at the next step's force evaluation
  return POST_NEIGHBOR | MIN_POST_NEIGHBOR;
}

void FixGPDBonds::configure(double cut, const gpd::TypePairTable<int> &bonded_types)
{
  cutoff = cut;
  bonded = bonded_types;
  configured = true;
}

void FixGPDBonds::init()
{
  if (!bonds_created && !configured)
    error->all(FLERR, "Fix {}: no pair_style gpd/bond configured the bonds; use pair_style gpd/bond", style);
  // breaks waiting in a restart file, or from the last step of the previous run
  int mine = any_deferred ? 1 : 0, anywhere = 0;
  MPI_Allreduce(&mine, &anywhere, 1, MPI_INT, MPI_MAX, world);
  deferred_anywhere = anywhere > 0;
}

void FixGPDBonds::setup_post_neighbor()
{
  // both send the reference positions to the ghosts first
  if (!bonds_created)
    create_bonds();
  else
    check_bonds();
  ++stamp;
  build_index();
}

void FixGPDBonds::post_neighbor()
{
  // exchange, sorting and new ghosts happen only on reneighbouring steps; the ghosts'
  // reference positions give X_ij of bonds to them (core/bond_table.h), for every client
  ++stamp;
  if (bonds_created) communicate_reference();
  build_index();
}

/* ----------------------------------------------------------------------
   local index of the closest image of every partner, valid until the next reneighbouring
------------------------------------------------------------------------- */

void FixGPDBonds::build_index()
{
  const int nlocal = atom->nlocal;
  index.assign((size_t) nlocal * maxbond, -1);
  if (!bonds_created) return;
  bool missing = false;
  tagint miss_i = 0, miss_j = 0;
  for (int i = 0; i < nlocal; i++) {
    for (int k = 0; k < npartner[i]; k++) {
      int j = atom->map(partner[i][k]);
      if (j < 0) {
        // an atom without stress of its own (a fragment) may lose sight of a partner: the bond
        // is left out while the partner is out of reach (its partner, if it has stress, still
        // needs this atom and reports it)
        if (intact(i, k) && !missing && !(state[i] & stressless_mask)) {
          missing = true;
          miss_i = atom->tag[i];
          miss_j = partner[i][k];
        }
        continue;
      }
      index[(size_t) i * maxbond + k] = gpd::encode_partner(domain->closest_image(i, j), intact(i, k));
    }
  }
  report_missing_partner(missing, miss_i, miss_j, false);
}

/* ----------------------------------------------------------------------
   collective: a rank did not find the partner of an intact bond. Atoms lost through a
   fixed boundary are the usual cause; otherwise the bond is longer than the ghost cutoff
   (the run blew up, or the cutoff is too short), or at a run setup the partner was deleted.
------------------------------------------------------------------------- */

void FixGPDBonds::report_missing_partner(bool missing, tagint atom_id, tagint partner_id, bool at_setup)
{
  int who = missing ? comm->me : comm->nprocs, first = 0;
  MPI_Allreduce(&who, &first, 1, MPI_INT, MPI_MIN, world);
  if (first == comm->nprocs) return;
  bigint nlocal = atom->nlocal, count = 0;
  MPI_Allreduce(&nlocal, &count, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  if (count < atom->natoms) {
    // through a fixed boundary, or a blow-up: LAMMPS drops atoms with non-finite positions
    int nonfinite_local = 0, nonfinite = 0;
    double **x = atom->x, **v = atom->v;
    for (int i = 0; i < atom->nlocal && !nonfinite_local; i++)
      for (int d = 0; d < 3; d++)
        if (!std::isfinite(x[i][d]) || !std::isfinite(v[i][d])) nonfinite_local = 1;
    MPI_Allreduce(&nonfinite_local, &nonfinite, 1, MPI_INT, MPI_MAX, world);
    bool fixed = false;
    for (int d = 0; d < domain->dimension; d++)
      if (domain->boundary[d][0] == 1 || domain->boundary[d][1] == 1) fixed = true;
    if (nonfinite || !fixed)
      error->all(FLERR,
                 "pair gpd/bond: {} atoms were lost ({} of {} left){}: the run is unstable (it blew "
                 "up); reduce the timestep (the log gives the stable step)",
                 atom->natoms - count, count, atom->natoms,
                 nonfinite ? " and atoms have non-finite positions or velocities" : "");
    error->all(FLERR,
               "pair gpd/bond: {} atoms were lost ({} of {} left): they left the box through a "
               "non-periodic fixed boundary ('f') and their bonded partners lost them; use a "
               "shrink-wrapped boundary (boundary s or m) or walls (fix wall/...) to keep the "
               "particles in the box (if the run blew up instead, reduce the timestep)",
               atom->natoms - count, count, atom->natoms);
  }
  tagint ids[2] = {atom_id, partner_id};
  MPI_Bcast(ids, 2, MPI_LMP_TAGINT, first, world);
  if (at_setup)
    error->all(FLERR,
               "pair gpd/bond: atom {} lost its bond partner {}: atoms were deleted after the bonds "
               "were created (delete_atoms), or the partner is farther than the ghost cutoff; do not "
               "delete bonded atoms, or increase 'comm_modify cutoff'",
               ids[0], ids[1]);
  error->all(FLERR,
             "pair gpd/bond: bond partner {} of atom {} is not known on its processor (the bond is "
             "longer than the ghost cutoff): if the run is stable, increase 'comm_modify cutoff' or "
             "the neighbor skin; if it blew up, reduce the timestep (the log gives the stable step)",
             ids[1], ids[0]);
}

gpd::BondTable FixGPDBonds::table() const
{
  gpd::BondTable t;
  t.slots = maxbond;
  t.count = npartner;
  t.partner = index.data();
  t.dim = domain->dimension;
  t.length = maxbond > 0 && len ? len[0] : nullptr;
  t.x0 = x0 ? x0[0] : nullptr;
  const int periodic[3] = {domain->xperiodic, domain->yperiodic, domain->zperiodic};
  for (int d = 0; d < 3; d++) t.period[d] = periodic[d] && d < t.dim ? prd0[d] : 0.0;
  t.bits = maxbond > 0 && bits ? bits[0] : nullptr;
  return t;
}

bool FixGPDBonds::reference_vector(int i, int k, double *X) const
{
  if (partner_index(i, k) < 0) return false;
  const gpd::Vec<3> e = table().X(i, k);
  for (int d = 0; d < 3; d++) X[d] = e[d];
  return true;
}

/* ----------------------------------------------------------------------
   Bonds from the reference configuration (the positions at the first run). Each side
   computes X_ij from the same unwrapped reference positions with an odd minimum image,
   so the two stored vectors are exact negatives (core/geometry.h).
------------------------------------------------------------------------- */

void FixGPDBonds::create_bonds()
{
  if (!configured) error->all(FLERR, "Fix {}: no pair_style gpd/bond configured the bonds", style);
  if (domain->triclinic) error->all(FLERR, "pair_style gpd/bond does not support triclinic boxes");

  // pairs at exactly 2h on a lattice carry zero kernel weight; exclude them whatever the
  // round-off of the lattice positions, so the bond count does not depend on it
  const double cutsq = cutoff * cutoff * (1.0 - 1.0e-9);
  const int dim = domain->dimension;
  const double prd[3] = {domain->xprd, domain->yprd, domain->zprd};
  const int periodic[3] = {domain->xperiodic, domain->yperiodic, dim == 3 ? domain->zperiodic : 0};
  for (int d = 0; d < dim; d++)
    if (periodic[d] && prd[d] <= 2.0 * cutoff)
      error->all(FLERR,
                 "pair gpd/bond: periodic box length {} in dimension {} must exceed twice the "
                 "bond cutoff 2h = {}; enlarge the box or reduce h",
                 prd[d], "xyz"[d], cutoff);

  // reference positions, unwrapped, sent unshifted to ghosts
  const int nlocal = atom->nlocal;
  double **x = atom->x;
  imageint *image = atom->image;
  for (int i = 0; i < nlocal; i++) domain->unmap(x[i], image[i], x0[i]);
  communicate_reference();

  // the candidates: local and ghost atoms in the cells around each atom (positions x, whose
  // nearest image of a partner is its reference vector at the first run); a grid, not a
  // neighbour list of LAMMPS, which would keep about 125 partners per atom (0.5 kB) in
  // pages the process keeps after the list is gone
  const int *type = atom->type;
  const tagint *tag = atom->tag;
  gpd::CellGrid grid;
  grid.build(nlocal + atom->nghost > 0 ? x[0] : nullptr, nlocal + atom->nghost, dim, cutoff);

  // Each particle's partners, sorted by tag (the same summation order on any number of
  // ranks), gathered twice into one reused buffer: once to size the slots, once to fill
  // them. A list of every particle's candidates at once was the peak of the whole run's
  // memory (32 bytes per candidate, in small allocations the heap kept afterwards).
  struct Candidate {
    tagint tag;
    double d[3];
  };
  std::vector<Candidate> found;
  auto gather = [&](int i) {
    found.clear();
    grid.for_each_near(x[i], [&](int j) {
      if (j == i || !bonded(type[i], type[j])) return;
      // far in x: not the nearest image, or no partner (x and the reference differ by round-off)
      double xsq = 0.0;
      for (int d = 0; d < dim; d++) xsq += (x[j][d] - x[i][d]) * (x[j][d] - x[i][d]);
      if (xsq > cutsq * (1.0 + 1.0e-6)) return;
      Candidate c{tag[j], {0.0, 0.0, 0.0}};
      double rsq = 0.0;
      for (int d = 0; d < dim; d++) {
        c.d[d] = x0[j][d] - x0[i][d];
        if (periodic[d]) c.d[d] = gpd::minimum_image_component(c.d[d], prd[d]);
        rsq += c.d[d] * c.d[d];
      }
      if (rsq < cutsq && rsq > 0.0) found.push_back(c);
    });
    std::sort(found.begin(), found.end(), [](const Candidate &a, const Candidate &b) { return a.tag < b.tag; });
    found.erase(std::unique(found.begin(), found.end(),
                            [](const Candidate &a, const Candidate &b) { return a.tag == b.tag; }),
                found.end());
  };
  int mymax = 0;
  bigint mycount = 0;
  for (int i = 0; i < nlocal; i++) {
    gather(i);
    mymax = std::max(mymax, (int) found.size());
    mycount += found.size();
  }
  int newmax = 0;
  MPI_Allreduce(&mymax, &newmax, 1, MPI_INT, MPI_MAX, world);
  bigint total = 0;
  MPI_Allreduce(&mycount, &total, 1, MPI_LMP_BIGINT, MPI_SUM, world);

  resize_slots(std::max(newmax, 1));
  ensure_bond_rows(nlocal);
  const int changed = change_mask();
  for (int i = 0; i < nlocal; i++) {
    npartner[i] = 0;
    state[i] = changed | SEEN_BIT;
  }
  for (int i = 0; i < nlocal; i++) {
    gather(i);
    npartner[i] = (int) found.size();
    for (int k = 0; k < npartner[i]; k++) {
      partner[i][k] = found[k].tag;
      len[i][k] = gpd::reference_length(found[k].d);
      bits[i][k] = (gpd::BondBits) gpd::bond_bits::kIntact;
    }
  }
  bonds_created = true;
  for (int d = 0; d < 3; d++) prd0[d] = prd[d];

  if (comm->me == 0) {
    const bigint natoms = atom->natoms;
    utils::logmesg(lmp, "pair gpd/bond: created {} virtual bonds ({:.2f} per particle, at most {})\n", total / 2,
                   natoms ? (double) total / natoms : 0.0, newmax);
  }
}

void FixGPDBonds::communicate_reference()
{
  comm->forward_comm(this);
}

bool FixGPDBonds::within_bond_reach(int i, int j) const
{
  const int dim = domain->dimension;
  const int periodic[3] = {domain->xperiodic, domain->yperiodic, dim == 3 ? domain->zperiodic : 0};
  double rsq = 0.0;
  for (int d = 0; d < dim; d++) {
    double e = x0[j][d] - x0[i][d];
    if (periodic[d]) e = gpd::minimum_image_component(e, prd0[d]);
    rsq += e * e;
  }
  // the same threshold as create_bonds()
  return rsq < cutoff * cutoff * (1.0 - 1.0e-9);
}

/* ----------------------------------------------------------------------
   At the setup of every later run: each bond's partner must still be the atom it was
   created with. Commands that delete or renumber atoms (delete_atoms, reset_atoms id)
   would otherwise silently connect the wrong atoms.
------------------------------------------------------------------------- */

void FixGPDBonds::check_bonds()
{
  communicate_reference();
  const int dim = domain->dimension;
  const int periodic[3] = {domain->xperiodic, domain->yperiodic, dim == 3 ? domain->zperiodic : 0};
  const tagint *tag = atom->tag;
  int bad = 0;
  tagint bad_i = 0, bad_j = 0;
  for (int i = 0; i < atom->nlocal && !bad; i++) {
    for (int k = 0; k < npartner[i]; k++) {
      const int j = atom->map(partner[i][k]);
      if (j < 0) {
        if (intact(i, k)) {
          bad = 1;
          bad_i = tag[i];
          bad_j = partner[i][k];
          break;
        }
        continue;
      }
      double e[3] = {0.0, 0.0, 0.0};
      for (int d = 0; d < dim; d++) {
        e[d] = x0[j][d] - x0[i][d];
        if (periodic[d]) e[d] = gpd::minimum_image_component(e[d], prd0[d]);
      }
      // a partner renumbered to another atom lies at another distance (only a symmetry of
      // the lattice that maps every bond of every atom onto one of the same length escapes)
      if (std::fabs(gpd::reference_length(e) - len[i][k]) > 1.0e-6 * len[i][k]) {
        bad = 2;
        bad_i = tag[i];
        bad_j = partner[i][k];
        break;
      }
    }
  }
  // a lost partner first (lost atoms are named as such), then a renumbered one; the lowest
  // rank that found a problem reports it, so every rank stops with one message
  report_missing_partner(bad == 1, bad_i, bad_j, true);
  int who = bad ? comm->me : comm->nprocs, first = 0;
  MPI_Allreduce(&who, &first, 1, MPI_INT, MPI_MIN, world);
  if (first == comm->nprocs) {
    check_new_atoms();
    return;
  }
  tagint ids[2] = {bad_i, bad_j};
  MPI_Bcast(ids, 2, MPI_LMP_TAGINT, first, world);
  error->all(FLERR,
             "pair gpd/bond: the bond of atom {} to atom {} no longer matches the atoms it was "
             "created with: atom IDs changed after the bonds were created (delete_atoms with "
             "compress yes, reset_atoms id); keep atom IDs fixed once bonds exist",
             ids[0], ids[1]);
}

/* ----------------------------------------------------------------------
   At a run setup after the bonds exist: atoms that appeared since (create_atoms, read_data
   add, fix deposit) have no bonds. Atoms of types that can be bonded are reported once;
   atoms that are unbonded because no partner is within reach were seen and are legal.
------------------------------------------------------------------------- */

void FixGPDBonds::check_new_atoms()
{
  const int ntypes = atom->ntypes;
  std::vector<char> bondable(ntypes + 1, 0);
  for (int a = 1; a <= ntypes; a++)
    for (int b = 1; b <= ntypes; b++)
      if (a <= bonded.ntypes() && b <= bonded.ntypes() && bonded(a, b)) bondable[a] = 1;
  bigint mine = 0, total = 0;
  for (int i = 0; i < atom->nlocal; i++) {
    if (state[i] & SEEN_BIT) continue;
    if (bondable[atom->type[i]]) ++mine;
    state[i] |= SEEN_BIT;    // reported once
  }
  MPI_Allreduce(&mine, &total, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  if (total > 0 && comm->me == 0)
    error->warning(FLERR,
                   "pair gpd/bond: {} atoms of bonded types appeared after the bonds were made "
                   "(create_atoms, read_data add, fix deposit, ...): they get no virtual bonds and move "
                   "as free particles without stress. Create all particles of the solid before the "
                   "first run; give particles that are meant to stay unbonded a type without bonds "
                   "(NULL material or 'pair_coeff I J none')",
                   total);
}

/* ----------------------------------------------------------------------
   breaking, counted once per bond by the lower-ID end
------------------------------------------------------------------------- */

void FixGPDBonds::break_bond(int i, int k, gpd::BreakReason why, bool deferred)
{
  if (deferred) {
    bits[i][k] = (gpd::BondBits) (bits[i][k] | gpd::break_bits(why) | gpd::bond_bits::kPending);
    any_deferred = true;
    // the atoms to visit when the breaks are applied, valid while the local indices are
    // (until the next reneighbouring: then every atom is scanned)
    if (deferred_stamp != stamp) {
      deferred_atoms.clear();
      deferred_stamp = stamp;
    }
    if (deferred_atoms.empty() || deferred_atoms.back() != i) deferred_atoms.push_back(i);
    deferred_uncommitted += 1.0;
  } else {
    bits[i][k] = (gpd::BondBits) ((bits[i][k] & ~gpd::bond_bits::kIntact) | gpd::break_bits(why));
    deactivate_slot(i, k);
  }
  // clients recompute what depends on the bond (D_i now; the pair's correction, from the
  // same intact bonds until the deferred break is applied)
  state[i] |= change_mask();
  if (atom->tag[i] < partner[i][k]) uncommitted[(int) why] += 1.0;
}

// the partner index of a bond that is no longer intact gets the sign of an inactive one
// (core/bond_table.h, encode_partner), so the bond loops skip it from now on
void FixGPDBonds::deactivate_slot(int i, int k)
{
  const size_t s = (size_t) i * maxbond + k;
  if (s < index.size()) index[s] = gpd::encode_partner(gpd::decode_partner(index[s]), false);
}

void FixGPDBonds::deferred_break_atoms(std::vector<int> &atoms) const
{
  atoms.clear();
  if (!any_deferred) return;
  if (deferred_stamp == stamp) {
    atoms = deferred_atoms;
    return;
  }
  for (int i = 0; i < atom->nlocal; i++)
    for (int k = 0; k < npartner[i]; k++)
      if (bits[i][k] & gpd::bond_bits::kPending) {
        atoms.push_back(i);
        break;
      }
}

void FixGPDBonds::apply_deferred_breaks()
{
  deferred_anywhere = false;
  if (!any_deferred) return;
  any_deferred = false;
  constexpr int mask = gpd::bond_bits::kPending | gpd::bond_bits::kIntact;
  const int changed = change_mask();
  auto apply = [&](int i) {
    for (int k = 0; k < npartner[i]; k++)
      if (bits[i][k] & gpd::bond_bits::kPending) {
        bits[i][k] = (gpd::BondBits) (bits[i][k] & ~mask);
        deactivate_slot(i, k);
        state[i] |= changed;
      }
  };
  // the atoms that broke bonds since the last reneighbouring; after one (atoms moved, or
  // came from a restart file with waiting breaks) all of them
  if (deferred_stamp == stamp)
    for (const int i : deferred_atoms) apply(i);
  else
    for (int i = 0; i < atom->nlocal; i++) apply(i);
  deferred_atoms.clear();
}

void FixGPDBonds::commit_breaks()
{
  double mine[4] = {uncommitted[0], uncommitted[1], uncommitted[2], deferred_uncommitted}, total[4];
  MPI_Allreduce(mine, total, 4, MPI_DOUBLE, MPI_SUM, world);
  for (int r = 0; r < 3; r++) {
    nbroken[r] += total[r];
    uncommitted[r] = 0.0;
  }
  if (total[3] > 0.0) deferred_anywhere = true;
  deferred_uncommitted = 0.0;
}

double FixGPDBonds::released_energy() const
{
  double total = 0.0;
  MPI_Allreduce(&released_local, &total, 1, MPI_DOUBLE, MPI_SUM, world);
  return total;
}

/* ----------------------------------------------------------------------
   client columns and flags
------------------------------------------------------------------------- */

void FixGPDBonds::allocate_column(Column &c, int nrows)
{
  const int w = c.per_bond ? c.width * maxbond : c.width;
  if (c.per_bond) nrows = bond_grown;
  memory->destroy(c.data);
  if (c.per_bond) return;    // made at the first write (writable_bond_column)
  if (w > 0 && nrows > 0) {
    memory->create(c.data, nrows, w, "gpd/bonds:column");
    for (int i = 0; i < nrows; i++)
      for (int q = 0; q < w; q++) c.data[i][q] = c.per_bond ? 0.0 : c.init;
  }
}

int FixGPDBonds::add_bond_column(const std::string &name, int width)
{
  for (size_t k = 0; k < columns.size(); k++)
    if (columns[k].name == name) {
      if (!columns[k].per_bond || columns[k].width != width)
        error->all(FLERR, "Fix {}: column {} exists with another layout", style, name);
      return (int) k;
    }
  columns.push_back({name, width, true, 0.0, nullptr});
  allocate_column(columns.back(), grown);
  maxexchange = per_atom_values(maxbond);
  return (int) columns.size() - 1;
}

int FixGPDBonds::add_atom_column(const std::string &name, int width, double init)
{
  for (size_t k = 0; k < columns.size(); k++)
    if (columns[k].name == name) {
      if (columns[k].per_bond || columns[k].width != width)
        error->all(FLERR, "Fix {}: column {} exists with another layout", style, name);
      return (int) k;
    }
  columns.push_back({name, width, false, init, nullptr});
  allocate_column(columns.back(), grown);
  maxexchange = per_atom_values(maxbond);
  return (int) columns.size() - 1;
}

int FixGPDBonds::add_atom_flag(const std::string &name, bool on_change)
{
  for (const Flag &f : flags)
    if (f.name == name) return f.mask;
  if (flags.size() >= 30) error->all(FLERR, "Fix {}: too many atom flags", style);
  const int mask = 1 << (int) flags.size();
  flags.push_back({name, mask, on_change});
  // atoms whose bonds exist already have not been seen by the new client
  if (on_change)
    for (int i = 0; i < grown; i++) state[i] |= mask;
  return mask;
}

int FixGPDBonds::find_column(const std::string &name) const
{
  for (size_t k = 0; k < columns.size(); k++)
    if (columns[k].name == name) return (int) k;
  return -1;
}

double *FixGPDBonds::bond_column(int id) const
{
  return columns[id].data ? columns[id].data[0] : nullptr;
}

double *FixGPDBonds::writable_bond_column(int id)
{
  make_bond_column(columns[id]);
  return bond_column(id);
}

// storage of a per-bond column for the rows of the bond arrays, all zeros
void FixGPDBonds::make_bond_column(Column &c)
{
  const int w = c.width * maxbond;
  if (c.data || w == 0 || bond_grown == 0) return;
  memory->create(c.data, bond_grown, w, "gpd/bonds:column");
  for (int i = 0; i < bond_grown; i++)
    for (int q = 0; q < w; q++) c.data[i][q] = 0.0;
}

double *FixGPDBonds::atom_column(int id) const
{
  return columns[id].data ? columns[id].data[0] : nullptr;
}

int FixGPDBonds::change_mask() const
{
  int m = 0;
  for (const Flag &f : flags)
    if (f.on_change) m |= f.mask;
  return m;
}

void FixGPDBonds::resize_slots(int newmax)
{
  if (newmax == maxbond) return;
  maxbond = newmax;
  memory->destroy(partner);
  memory->destroy(len);
  memory->destroy(bits);
  bond_grown = std::max(std::min(grown, atom->nlocal + 1), 1);
  const int rows = bond_grown;
  memory->create(partner, rows, maxbond, "gpd/bonds:partner");
  memory->create(len, rows, maxbond, "gpd/bonds:len");
  memory->create(bits, rows, maxbond, "gpd/bonds:bits");
  for (Column &c : columns)
    if (c.per_bond) allocate_column(c, rows);
  maxexchange = per_atom_values(maxbond);
}

/* ----------------------------------------------------------------------
   restart: the layout (slots, columns, flags) and the global counts; per atom its bonds
------------------------------------------------------------------------- */

// called on every rank (the released energy is summed here; rank 0 keeps it on reading)
void FixGPDBonds::write_restart(FILE *fp)
{
  const double released = released_energy();
  if (comm->me != 0) return;
  std::vector<double> list = {RESTART_VERSION, bonds_created ? 1.0 : 0.0, (double) maxbond, prd0[0],
                              prd0[1], prd0[2], nbroken[0], nbroken[1], nbroken[2], released};
  auto put_name = [&](const std::string &s) {
    list.push_back((double) s.size());
    for (char ch : s) list.push_back((double) (unsigned char) ch);
  };
  list.push_back((double) columns.size());
  for (const Column &c : columns) {
    put_name(c.name);
    list.push_back(c.per_bond ? 1.0 : 0.0);
    list.push_back(c.width);
    list.push_back(c.init);
  }
  list.push_back((double) flags.size());
  for (const Flag &f : flags) {
    put_name(f.name);
    list.push_back(f.on_change ? 1.0 : 0.0);
  }
  const int size = (int) (list.size() * sizeof(double));
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(list.data(), sizeof(double), list.size(), fp);
}

void FixGPDBonds::restart(char *buf)
{
  const auto *list = (const double *) buf;
  int m = 0;
  if (list[m++] != RESTART_VERSION)
    error->all(FLERR, "Fix {}: the restart file was written by another version of the GPD package; "
                      "rerun the input that wrote it with this version", style);
  bonds_created = list[m++] > 0.5;
  const int slots = (int) list[m++];
  for (double &p : prd0) p = list[m++];
  for (double &n : nbroken) n = list[m++];
  released_local = list[m++];
  if (comm->me != 0) released_local = 0.0;
  auto get_name = [&]() {
    const int len = (int) list[m++];
    std::string s;
    for (int c = 0; c < len; c++) s.push_back((char) (int) list[m++]);
    return s;
  };
  for (Column &c : columns) memory->destroy(c.data);
  columns.clear();
  const int ncol = (int) list[m++];
  for (int k = 0; k < ncol; k++) {
    Column c{get_name(), 0, false, 0.0, nullptr};
    c.per_bond = list[m++] > 0.5;
    c.width = (int) list[m++];
    c.init = list[m++];
    columns.push_back(c);
  }
  flags.clear();
  const int nflag = (int) list[m++];
  for (int k = 0; k < nflag; k++) {
    const std::string name = get_name();
    flags.push_back({name, 1 << k, list[m++] > 0.5});
  }
  maxbond = 0;
  resize_slots(slots);
  for (Column &c : columns)
    if (!c.per_bond) allocate_column(c, std::max(grown, 1));
}

/* ---------------------------------------------------------------------- */

void FixGPDBonds::grow_arrays(int nmax)
{
  const int oldmax = grown;
  memory->grow(npartner, nmax, "gpd/bonds:npartner");
  memory->grow(state, nmax, "gpd/bonds:state");
  memory->grow(x0, nmax, 3, "gpd/bonds:x0");
  // the per-bond arrays grow with the local atoms only (ensure_bond_rows)
  for (Column &c : columns) {
    if (c.per_bond) continue;
    const int w = c.width;
    if (w == 0) continue;
    memory->grow(c.data, nmax, w, "gpd/bonds:column");
    for (int i = oldmax; i < nmax; i++)
      for (int q = 0; q < w; q++) c.data[i][q] = c.init;
  }
  const int changed = change_mask();
  for (int i = oldmax; i < nmax; i++) {    // atoms that appear later carry no bonds
    npartner[i] = 0;
    state[i] = changed;
  }
  grown = nmax;
}

// an atom created after the store exists (create_atoms, read_data add, fix deposit): no
// bonds, the columns' initial values, not seen by the store
void FixGPDBonds::set_arrays(int i)
{
  npartner[i] = 0;
  state[i] = change_mask();
  for (int d = 0; d < 3; d++) x0[i][d] = atom->x[i][d];
  for (Column &c : columns)
    if (!c.per_bond)
      for (int q = 0; q < c.width; q++) c.data[i][q] = c.init;
}

// Rows of the per-bond arrays for atom indices below n (at most atom->nmax). Only local
// atoms have bonds, and LAMMPS gives ghosts the indices above the local ones, so with many
// ghosts (periodic boxes, many ranks) this keeps the bonds' memory to the local atoms.
void FixGPDBonds::ensure_bond_rows(int n)
{
  if (n <= bond_grown || maxbond <= 0) return;
  const int rows = std::min(std::max(n, bond_grown + bond_grown / 4 + 16), std::max(grown, n));
  memory->grow(partner, rows, maxbond, "gpd/bonds:partner");
  memory->grow(len, rows, maxbond, "gpd/bonds:len");
  memory->grow(bits, rows, maxbond, "gpd/bonds:bits");
  for (Column &c : columns) {
    if (!c.per_bond || !c.data) continue;
    const int w = c.width * maxbond;
    if (w == 0) continue;
    memory->grow(c.data, rows, w, "gpd/bonds:column");
    for (int i = bond_grown; i < rows; i++)
      for (int q = 0; q < w; q++) c.data[i][q] = 0.0;
  }
  bond_grown = rows;
}

void FixGPDBonds::copy_arrays(int i, int j, int)
{
  ensure_bond_rows(j + 1);
  npartner[j] = npartner[i];
  state[j] = state[i];
  std::memcpy(x0[j], x0[i], 3 * sizeof(double));
  const int n = npartner[i];
  if (n > 0) {
    std::memcpy(partner[j], partner[i], n * sizeof(tagint));
    std::memcpy(len[j], len[i], n * sizeof(double));
    std::memcpy(bits[j], bits[i], n * sizeof(gpd::BondBits));
  }
  for (Column &c : columns) {
    const int w = c.per_bond ? c.width * n : c.width;
    if (w > 0 && c.data) std::memcpy(c.data[j], c.data[i], w * sizeof(double));
  }
}

int FixGPDBonds::per_atom_values(int nbond) const
{
  int atom_cols = 0, bond_cols = 0;
  for (const Column &c : columns) (c.per_bond ? bond_cols : atom_cols) += c.width;
  return 2 + 3 + atom_cols + nbond * (3 + bond_cols);
}

int FixGPDBonds::pack_atom(int i, double *buf) const
{
  int m = 0;
  buf[m++] = npartner[i];
  buf[m++] = state[i];
  for (int d = 0; d < 3; d++) buf[m++] = x0[i][d];
  for (const Column &c : columns)
    if (!c.per_bond)
      for (int q = 0; q < c.width; q++) buf[m++] = c.data[i][q];
  for (int k = 0; k < npartner[i]; k++) {
    buf[m++] = ubuf(partner[i][k]).d;
    buf[m++] = len[i][k];
    buf[m++] = bits[i][k];
    for (const Column &c : columns)
      if (c.per_bond)
        for (int q = 0; q < c.width; q++) buf[m++] = c.data ? c.data[i][c.width * k + q] : 0.0;
  }
  return m;
}

int FixGPDBonds::unpack_atom(int i, const double *buf)
{
  ensure_bond_rows(i + 1);
  int m = 0;
  npartner[i] = (int) buf[m++];
  state[i] = (int) buf[m++];
  for (int d = 0; d < 3; d++) x0[i][d] = buf[m++];
  for (Column &c : columns)
    if (!c.per_bond)
      for (int q = 0; q < c.width; q++) c.data[i][q] = buf[m++];
  if (npartner[i] > maxbond)
    error->one(FLERR, "Fix {}: atom carries {} bonds but only {} slots exist (corrupt restart?)", style,
               npartner[i], maxbond);
  for (int k = 0; k < npartner[i]; k++) {
    partner[i][k] = (tagint) ubuf(buf[m++]).i;
    len[i][k] = buf[m++];
    bits[i][k] = (gpd::BondBits) buf[m++];
    if (bits[i][k] & gpd::bond_bits::kPending) any_deferred = true;
    for (Column &c : columns)
      if (c.per_bond)
        for (int q = 0; q < c.width; q++) {
          const double value = buf[m++];
          if (value != 0.0) make_bond_column(c);
          if (c.data) c.data[i][c.width * k + q] = value;
        }
  }
  return m;
}

int FixGPDBonds::pack_exchange(int i, double *buf)
{
  return pack_atom(i, buf);
}

int FixGPDBonds::unpack_exchange(int nlocal, double *buf)
{
  return unpack_atom(nlocal, buf);
}

int FixGPDBonds::pack_restart(int i, double *buf)
{
  const int n = pack_atom(i, buf + 1);
  buf[0] = n + 1;
  return n + 1;
}

void FixGPDBonds::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int i = 0; i < nth; i++) m += static_cast<int>(extra[nlocal][m]);
  m++;
  unpack_atom(nlocal, &extra[nlocal][m]);
  state[nlocal] |= change_mask() | SEEN_BIT;
}

int FixGPDBonds::size_restart(int i)
{
  return 1 + per_atom_values(npartner[i]);
}

int FixGPDBonds::maxsize_restart()
{
  return 1 + per_atom_values(maxbond);
}

int FixGPDBonds::pack_forward_comm(int n, int *list_, double *buf, int, int *)
{
  int m = 0;
  for (int ii = 0; ii < n; ii++) {
    const int j = list_[ii];
    buf[m++] = x0[j][0];
    buf[m++] = x0[j][1];
    buf[m++] = x0[j][2];
  }
  return m;
}

void FixGPDBonds::unpack_forward_comm(int n, int first, double *buf)
{
  int m = 0;
  for (int i = first; i < first + n; i++) {
    x0[i][0] = buf[m++];
    x0[i][1] = buf[m++];
    x0[i][2] = buf[m++];
  }
}

double FixGPDBonds::memory_usage()
{
  int atom_cols = 0, bond_cols = 0;
  for (const Column &c : columns)
    if (!c.per_bond)
      atom_cols += c.width;
    else if (c.data)
      bond_cols += c.width;
  const double rows = grown;
  double bytes = rows * (2.0 * sizeof(int) + (3.0 + atom_cols) * sizeof(double));
  bytes += (double) bond_grown * maxbond *
      (sizeof(**partner) + sizeof(**bits) + sizeof(**len) + bond_cols * sizeof(double));
  bytes += (double) index.capacity() * sizeof(int);
  return bytes;
}
