/* ----------------------------------------------------------------------
   GPD for LAMMPS: General Particle Dynamics for rock fracture (GPL-2.0).
------------------------------------------------------------------------- */

#include "fix_gpd_bonds.h"

#include "pair_gpd_bond.h"

#include "geometry.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "update.h"

#include <algorithm>
#include <cstring>
#include <utility>
#include <vector>

using namespace LAMMPS_NS;
using namespace FixConst;

FixGPDBonds::FixGPDBonds(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), maxbond(0), npartner(nullptr), partner(nullptr), ref(nullptr),
    omega(nullptr), bondbits(nullptr), cohesive(nullptr), lcorr(nullptr), stiffness(nullptr), state(nullptr), topology_stamp(0), bonds_created(false),
    x0(nullptr), list(nullptr), grown(0), prd0{0.0, 0.0, 0.0}
{
  if (narg != 3)
    error->all(FLERR, "Fix {} is created by pair_style gpd/bond; do not define it in an input", style);

  restart_global = 1;
  restart_peratom = 1;
  create_attribute = 0;
  maxexchange_dynamic = 1;
  comm_forward = 3;

  FixGPDBonds::grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
  maxexchange = per_atom_values();
}

FixGPDBonds::~FixGPDBonds()
{
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
  memory->destroy(npartner);
  memory->destroy(partner);
  memory->destroy(ref);
  memory->destroy(omega);
  memory->destroy(bondbits);
  memory->destroy(cohesive);
  memory->destroy(lcorr);
  memory->destroy(stiffness);
  memory->destroy(state);
  memory->destroy(x0);
}

int FixGPDBonds::setmask()
{
  return POST_NEIGHBOR | MIN_POST_NEIGHBOR;
}

void FixGPDBonds::init()
{
  // The occasional list is only used once, to create the bonds at the first run.
  if (!bonds_created) neighbor->add_request(this, NeighConst::REQ_FULL | NeighConst::REQ_OCCASIONAL);
}

void FixGPDBonds::init_list(int, NeighList *ptr)
{
  list = ptr;
}

void FixGPDBonds::setup_post_neighbor()
{
  if (!bonds_created)
    create_bonds();
  else
    check_bonds();
  post_neighbor();
}

void FixGPDBonds::post_neighbor()
{
  // exchange, sorting and new ghosts happen only on reneighboring steps
  ++topology_stamp;
}

/* ----------------------------------------------------------------------
   Bonds from the reference configuration (the positions at the first run). Each side
   computes X_ij from the same unwrapped reference positions with an odd minimum image,
   so the two stored vectors are exact negatives (core/geometry.h).
------------------------------------------------------------------------- */

void FixGPDBonds::create_bonds()
{
  auto pair = dynamic_cast<PairGPDBond *>(force->pair_match("^gpd/bond", 0));
  if (!pair) error->all(FLERR, "Fix {} requires pair_style gpd/bond", style);
  if (!list) error->all(FLERR, "Fix {}: the neighbor list for bond creation was not built", style);
  if (domain->triclinic) error->all(FLERR, "pair_style gpd/bond does not support triclinic boxes");

  const double cut = pair->bond_cutoff();
  // pairs at exactly 2h on a lattice carry zero kernel weight; exclude them whatever the
  // round-off of the lattice positions, so the bond count does not depend on it
  const double cutsq = cut * cut * (1.0 - 1.0e-9);
  const int dim = domain->dimension;
  const double prd[3] = {domain->xprd, domain->yprd, domain->zprd};
  const int periodic[3] = {domain->xperiodic, domain->yperiodic, dim == 3 ? domain->zperiodic : 0};
  for (int d = 0; d < dim; d++)
    if (periodic[d] && prd[d] <= 2.0 * cut)
      error->all(FLERR,
                 "pair gpd/bond: periodic box length {} in dimension {} must exceed twice the "
                 "bond cutoff 2h = {}; enlarge the box or reduce h",
                 prd[d], "xyz"[d], cut);

  // reference positions, unwrapped, sent unshifted to ghosts
  const int nlocal = atom->nlocal;
  double **x = atom->x;
  imageint *image = atom->image;
  for (int i = 0; i < nlocal; i++) domain->unmap(x[i], image[i], x0[i]);
  communicate_reference();

  neighbor->build_one(list);
  const int *ilist = list->ilist;
  const int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;
  const int *type = atom->type;
  const tagint *tag = atom->tag;

  struct Candidate {
    tagint tag;
    double d[3];
  };
  std::vector<std::vector<Candidate>> found(nlocal);
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = ilist[ii];
    if (!pair->has_material(type[i])) continue;
    for (int jj = 0; jj < numneigh[i]; jj++) {
      const int j = firstneigh[i][jj] & NEIGHMASK;
      if (!pair->bonded(type[i], type[j])) continue;
      Candidate c{tag[j], {0.0, 0.0, 0.0}};
      double rsq = 0.0;
      for (int d = 0; d < dim; d++) {
        c.d[d] = x0[j][d] - x0[i][d];
        if (periodic[d]) c.d[d] = gpd::minimum_image_component(c.d[d], prd[d]);
        rsq += c.d[d] * c.d[d];
      }
      if (rsq < cutsq && rsq > 0.0) found[i].push_back(c);
    }
  }

  // sorted by partner tag: the same summation order on any number of ranks
  int mymax = 0;
  bigint mycount = 0;
  for (int i = 0; i < nlocal; i++) {
    auto &v = found[i];
    std::sort(v.begin(), v.end(), [](const Candidate &a, const Candidate &b) { return a.tag < b.tag; });
    v.erase(std::unique(v.begin(), v.end(), [](const Candidate &a, const Candidate &b) { return a.tag == b.tag; }),
            v.end());
    mymax = std::max(mymax, (int) v.size());
    mycount += v.size();
  }
  int newmax = 0;
  MPI_Allreduce(&mymax, &newmax, 1, MPI_INT, MPI_MAX, world);
  bigint total = 0;
  MPI_Allreduce(&mycount, &total, 1, MPI_LMP_BIGINT, MPI_SUM, world);

  resize_slots(std::max(newmax, 1));
  for (int i = 0; i < nlocal; i++) {
    npartner[i] = (int) found[i].size();
    for (int k = 0; k < npartner[i]; k++) {
      partner[i][k] = found[i][k].tag;
      for (int d = 0; d < 3; d++) ref[i][3 * k + d] = found[i][k].d[d];
      omega[i][k] = 1.0;
      bondbits[i][k] = 0;
      cohesive[i][2 * k] = cohesive[i][2 * k + 1] = 0.0;
    }
    state[i] = CORRECTION_STALE;
  }
  bonds_created = true;
  for (int d = 0; d < 3; d++) prd0[d] = prd[d];

  if (comm->me == 0) {
    const bigint natoms = atom->natoms;
    utils::logmesg(lmp, "pair gpd/bond: created {} virtual bonds ({:.2f} per particle, at most {})\n",
                   total / 2, natoms ? (double) total / natoms : 0.0, newmax);
  }
}

void FixGPDBonds::communicate_reference()
{
  comm->forward_comm(this);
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
        if (omega[i][k] > 0.0) {
          bad = 1;
          bad_i = tag[i];
          bad_j = partner[i][k];
          break;
        }
        continue;
      }
      double mismatch = 0.0, len = 0.0;
      for (int d = 0; d < dim; d++) {
        double e = x0[j][d] - x0[i][d] - ref[i][3 * k + d];
        if (periodic[d]) e = gpd::minimum_image_component(e, prd0[d]);
        mismatch += e * e;
        len += ref[i][3 * k + d] * ref[i][3 * k + d];
      }
      if (mismatch > 1.0e-12 * len) {
        bad = 2;
        bad_i = tag[i];
        bad_j = partner[i][k];
        break;
      }
    }
  }
  // the lowest rank that found a problem reports it, so every rank stops with one message
  int who = bad ? comm->me : comm->nprocs, first = 0;
  MPI_Allreduce(&who, &first, 1, MPI_INT, MPI_MIN, world);
  if (first == comm->nprocs) return;
  tagint ids[2] = {bad_i, bad_j};
  MPI_Bcast(&bad, 1, MPI_INT, first, world);
  MPI_Bcast(ids, 2, MPI_LMP_TAGINT, first, world);
  if (bad == 1)
    error->all(FLERR,
               "pair gpd/bond: atom {} lost its bond partner {}: atoms were deleted after the bonds "
               "were created (delete_atoms), or the partner is farther than the ghost cutoff; do not "
               "delete bonded atoms, or increase 'comm_modify cutoff'",
               ids[0], ids[1]);
  error->all(FLERR,
             "pair gpd/bond: the bond of atom {} to atom {} no longer matches the atoms it was "
             "created with: atom IDs changed after the bonds were created (delete_atoms with "
             "compress yes, reset_atoms id); keep atom IDs fixed once bonds exist",
             ids[0], ids[1]);
}

void FixGPDBonds::resize_slots(int newmax)
{
  if (newmax == maxbond) return;
  maxbond = newmax;
  memory->destroy(partner);
  memory->destroy(ref);
  memory->destroy(omega);
  memory->destroy(bondbits);
  memory->destroy(cohesive);
  memory->create(partner, atom->nmax, maxbond, "gpd/bonds:partner");
  memory->create(ref, atom->nmax, 3 * maxbond, "gpd/bonds:ref");
  memory->create(omega, atom->nmax, maxbond, "gpd/bonds:omega");
  memory->create(bondbits, atom->nmax, maxbond, "gpd/bonds:bondbits");
  memory->create(cohesive, atom->nmax, 2 * maxbond, "gpd/bonds:cohesive");
  maxexchange = per_atom_values();
}

/* ---------------------------------------------------------------------- */

void FixGPDBonds::write_restart(FILE *fp)
{
  if (comm->me == 0) {
    double list[5] = {bonds_created ? 1.0 : 0.0, (double) maxbond, prd0[0], prd0[1], prd0[2]};
    int size = 5 * sizeof(double);
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(list, sizeof(double), 5, fp);
  }
}

void FixGPDBonds::restart(char *buf)
{
  auto list = (double *) buf;
  bonds_created = list[0] > 0.5;
  resize_slots((int) list[1]);
  for (int d = 0; d < 3; d++) prd0[d] = list[2 + d];
}

/* ---------------------------------------------------------------------- */

void FixGPDBonds::grow_arrays(int nmax)
{
  const int oldmax = grown;
  memory->grow(npartner, nmax, "gpd/bonds:npartner");
  memory->grow(state, nmax, "gpd/bonds:state");
  memory->grow(lcorr, nmax, 9, "gpd/bonds:lcorr");
  memory->grow(stiffness, nmax, "gpd/bonds:stiffness");
  memory->grow(x0, nmax, 3, "gpd/bonds:x0");
  if (maxbond > 0) {
    memory->grow(partner, nmax, maxbond, "gpd/bonds:partner");
    memory->grow(ref, nmax, 3 * maxbond, "gpd/bonds:ref");
    memory->grow(omega, nmax, maxbond, "gpd/bonds:omega");
    memory->grow(bondbits, nmax, maxbond, "gpd/bonds:bondbits");
    memory->grow(cohesive, nmax, 2 * maxbond, "gpd/bonds:cohesive");
  }
  for (int i = oldmax; i < nmax; i++) {    // atoms that appear later carry no bonds
    npartner[i] = 0;
    state[i] = CORRECTION_STALE;
    stiffness[i] = 1.0;
  }
  grown = nmax;
}

void FixGPDBonds::copy_arrays(int i, int j, int)
{
  npartner[j] = npartner[i];
  state[j] = state[i];
  std::memcpy(lcorr[j], lcorr[i], 9 * sizeof(double));
  stiffness[j] = stiffness[i];
  std::memcpy(x0[j], x0[i], 3 * sizeof(double));
  const int n = npartner[i];
  if (n > 0) {
    std::memcpy(partner[j], partner[i], n * sizeof(tagint));
    std::memcpy(ref[j], ref[i], 3 * n * sizeof(double));
    std::memcpy(omega[j], omega[i], n * sizeof(double));
    std::memcpy(bondbits[j], bondbits[i], n * sizeof(int));
    std::memcpy(cohesive[j], cohesive[i], 2 * n * sizeof(double));
  }
}

int FixGPDBonds::pack_atom(int i, double *buf) const
{
  int m = 0;
  buf[m++] = npartner[i];
  buf[m++] = state[i];
  for (int k = 0; k < 9; k++) buf[m++] = lcorr[i][k];
  buf[m++] = stiffness[i];
  for (int d = 0; d < 3; d++) buf[m++] = x0[i][d];
  for (int k = 0; k < npartner[i]; k++) {
    buf[m++] = ubuf(partner[i][k]).d;
    buf[m++] = ref[i][3 * k];
    buf[m++] = ref[i][3 * k + 1];
    buf[m++] = ref[i][3 * k + 2];
    buf[m++] = omega[i][k];
    buf[m++] = bondbits[i][k];
    buf[m++] = cohesive[i][2 * k];
    buf[m++] = cohesive[i][2 * k + 1];
  }
  return m;
}

int FixGPDBonds::unpack_atom(int i, const double *buf)
{
  int m = 0;
  npartner[i] = (int) buf[m++];
  state[i] = (int) buf[m++];
  for (int k = 0; k < 9; k++) lcorr[i][k] = buf[m++];
  stiffness[i] = buf[m++];
  for (int d = 0; d < 3; d++) x0[i][d] = buf[m++];
  if (npartner[i] > maxbond)
    error->one(FLERR, "Fix {}: atom carries {} bonds but only {} slots exist (corrupt restart?)", style,
               npartner[i], maxbond);
  for (int k = 0; k < npartner[i]; k++) {
    partner[i][k] = (tagint) ubuf(buf[m++]).i;
    ref[i][3 * k] = buf[m++];
    ref[i][3 * k + 1] = buf[m++];
    ref[i][3 * k + 2] = buf[m++];
    omega[i][k] = buf[m++];
    bondbits[i][k] = (int) buf[m++];
    cohesive[i][2 * k] = buf[m++];
    cohesive[i][2 * k + 1] = buf[m++];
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
  state[nlocal] |= CORRECTION_STALE;
}

int FixGPDBonds::size_restart(int i)
{
  return 1 + 2 + 9 + 1 + 3 + 8 * npartner[i];
}

int FixGPDBonds::maxsize_restart()
{
  return 1 + per_atom_values();
}

int FixGPDBonds::pack_forward_comm(int n, int *list, double *buf, int, int *)
{
  int m = 0;
  for (int ii = 0; ii < n; ii++) {
    const int j = list[ii];
    buf[m++] = x0[j][0];
    buf[m++] = x0[j][1];
    buf[m++] = x0[j][2];
  }
  return m;
}

void FixGPDBonds::unpack_forward_comm(int n, int first, double *buf)
{
  int m = 0;
  const int last = first + n;
  for (int i = first; i < last; i++) {
    x0[i][0] = buf[m++];
    x0[i][1] = buf[m++];
    x0[i][2] = buf[m++];
  }
}

double FixGPDBonds::memory_usage()
{
  const double nmax = atom->nmax;
  return nmax * (2.0 * sizeof(int) + 12.0 * sizeof(double)) +
      nmax * maxbond * (sizeof(tagint) + sizeof(int) + 4.0 * sizeof(double));
}
