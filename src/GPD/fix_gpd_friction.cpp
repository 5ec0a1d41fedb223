/* ----------------------------------------------------------------------
   GPD for LAMMPS: General Particle Dynamics for rock fracture (GPL-2.0).
   fix ID group gpd/friction mu_k M keyword value ...
   Equation numbers refer to doc/theory.rst.
------------------------------------------------------------------------- */

#include "fix_gpd_friction.h"

#include "fix_gpd_bonds.h"
#include "pair_gpd_bond.h"

#include "corrected_sph.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "group.h"
#include "lattice.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "update.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

using gpd::kTouch;

// the overlap recovery of crack faces and fragments is not bounded
// (theory eq. 25a bounds only body pairs)
constexpr double kUnbounded = std::numeric_limits<double>::infinity();

FixGPDFriction::FixGPDFriction(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), contact_distance(0.0), use_bodies(false), prescribed_bit(0), pair(nullptr), bonds(nullptr),
    list(nullptr), list_built(-1), nmax(0), nmax_work(0), vf(nullptr), normal(nullptr), mass_of(nullptr), ncontact(nullptr), fcontact(nullptr), fdot(nullptr), col_face(-1),
    col_force(-1), forces_step(-1), fallback(false), idle(false), work(0.0), nstick(0.0), nslip(0.0)
{
  if (narg < 5 || strcmp(arg[3], "mu_k") != 0)
    error->all(FLERR, "fix gpd/friction: syntax is 'fix ID group gpd/friction mu_k M [mu_s S] "
                      "[weakening v_c] [bodies I J] [distance d] [overlap beta]'");
  law.mu_k = utils::numeric(FLERR, arg[4], false, lmp);
  if (!(law.mu_k >= 0.0)) error->all(FLERR, "fix gpd/friction: mu_k must be >= 0 (got {})", arg[4]);
  law.mu_s = law.mu_k;
  law.overlap_rate = 0.1;
  const int ntypes = atom->ntypes;
  body_pair = gpd::TypePairTable<int>(ntypes, 0);

  int iarg = 5;
  while (iarg < narg) {
    const std::string key = arg[iarg];
    if (iarg + 1 >= narg) error->all(FLERR, "fix gpd/friction: keyword {} needs a value", key);
    if (key == "mu_s") {
      law.mu_s = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      iarg += 2;
    } else if (key == "weakening") {
      law.v_weakening = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(law.v_weakening > 0.0))
        error->all(FLERR, "fix gpd/friction: weakening velocity v_c must be > 0 (got {})", arg[iarg + 1]);
      iarg += 2;
    } else if (key == "bodies") {
      if (iarg + 2 >= narg) error->all(FLERR, "fix gpd/friction: bodies needs two atom types I J");
      int ilo, ihi, jlo, jhi;
      utils::bounds(FLERR, arg[iarg + 1], 1, ntypes, ilo, ihi, error);
      utils::bounds(FLERR, arg[iarg + 2], 1, ntypes, jlo, jhi, error);
      body_pair.set(ilo, ihi, jlo, jhi, 1);
      body_type.resize(ntypes + 1, 0);
      for (int a = ilo; a <= ihi; a++) body_type[a] = 1;
      for (int b = jlo; b <= jhi; b++) body_type[b] = 1;
      use_bodies = true;
      iarg += 3;
    } else if (key == "types") {
      if (iarg + 4 >= narg) error->all(FLERR, "fix gpd/friction: types needs I J mu_k mu_s");
      TypeCoeff tc;
      utils::bounds(FLERR, arg[iarg + 1], 1, ntypes, tc.ilo, tc.ihi, error);
      utils::bounds(FLERR, arg[iarg + 2], 1, ntypes, tc.jlo, tc.jhi, error);
      tc.mu_k = utils::numeric(FLERR, arg[iarg + 3], false, lmp);
      tc.mu_s = utils::numeric(FLERR, arg[iarg + 4], false, lmp);
      if (!(tc.mu_k >= 0.0))
        error->all(FLERR, "fix gpd/friction: types {} {}: mu_k must be >= 0 (got {})", arg[iarg + 1], arg[iarg + 2],
                   arg[iarg + 3]);
      if (!(tc.mu_s >= tc.mu_k))
        error->all(FLERR, "fix gpd/friction: types {} {}: mu_s ({}) must be >= mu_k ({})", arg[iarg + 1],
                   arg[iarg + 2], tc.mu_s, tc.mu_k);
      type_coeffs.push_back(tc);
      iarg += 5;
    } else if (key == "distance") {
      contact_distance = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(contact_distance > 0.0))
        error->all(FLERR, "fix gpd/friction: contact distance must be > 0 (got {})", arg[iarg + 1]);
      iarg += 2;
    } else if (key == "prescribed") {
      const int g = group->find(arg[iarg + 1]);
      if (g < 0) error->all(FLERR, "fix gpd/friction: prescribed group {} does not exist", arg[iarg + 1]);
      prescribed_bit = group->bitmask[g];
      iarg += 2;
    } else if (key == "overlap") {
      law.overlap_rate = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(law.overlap_rate >= 0.0 && law.overlap_rate <= 1.0))
        error->all(FLERR, "fix gpd/friction: overlap rate must lie in [0, 1] (got {})", arg[iarg + 1]);
      iarg += 2;
    } else {
      error->all(FLERR,
                 "fix gpd/friction: unknown keyword '{}'; known: mu_s, weakening, bodies, types, "
                 "distance, prescribed, overlap",
                 key);
    }
  }
  if (!(law.mu_s >= law.mu_k))
    error->all(FLERR, "fix gpd/friction: mu_s ({}) must be >= mu_k ({})", law.mu_s, law.mu_k);
  // per type pair: the global law, with the coefficients of the last matching 'types'
  laws = gpd::TypePairTable<gpd::FrictionLaw>(ntypes, law);
  for (const TypeCoeff &tc : type_coeffs) {
    gpd::FrictionLaw lw = law;
    lw.mu_k = tc.mu_k;
    lw.mu_s = tc.mu_s;
    laws.set(tc.ilo, tc.ihi, tc.jlo, tc.jhi, lw);
  }

  vector_flag = 1;
  size_vector = 4;
  global_freq = 1;
  extvector = 0;
  peratom_flag = 1;
  size_peratom_cols = 3;
  peratom_freq = 1;
  restart_global = 1;
  comm_forward = 12;    // the largest: Fdot (9) and the surface vector (3) of the crack faces
  dynamic_group_allow = 0;
  grow();
}

FixGPDFriction::~FixGPDFriction()
{
  memory->destroy(vf);
  memory->destroy(normal);
  memory->destroy(mass_of);
  memory->destroy(ncontact);
  memory->destroy(fcontact);
  memory->destroy(fdot);
}

int FixGPDFriction::setmask()
{
  return POST_FORCE;
}

// The output (contact force per atom) exists from the start; the work arrays only once a
// step has contacts to solve (a body without cracks or bodies pays nothing for them).
void FixGPDFriction::grow()
{
  if (atom->nmax <= nmax) return;
  nmax = atom->nmax;
  memory->grow(fcontact, nmax, 3, "gpd/friction:fcontact");
  for (int i = 0; i < nmax; i++) fcontact[i][0] = fcontact[i][1] = fcontact[i][2] = 0.0;
  array_atom = fcontact;
}

void FixGPDFriction::grow_work()
{
  grow();
  if (nmax <= nmax_work) return;
  nmax_work = nmax;
  memory->grow(vf, nmax_work, 3, "gpd/friction:vf");
  memory->grow(normal, nmax_work, 4, "gpd/friction:normal");
  memory->grow(mass_of, nmax_work, "gpd/friction:mass");
  memory->grow(ncontact, nmax_work, "gpd/friction:ncontact");
  memory->grow(fdot, nmax_work, 12, "gpd/friction:fdot");
}

void FixGPDFriction::init()
{
  pair = PairGPDBond::find(lmp);
  if (!pair) error->all(FLERR, "fix gpd/friction requires pair_style gpd/bond");
  bonds = FixGPDBonds::find(lmp);
  if (!bonds) error->all(FLERR, "fix gpd/friction: pair gpd/bond has no bond store yet");
  fallback = bonds->fallback_contact_id() == id;
  // the contact forces of the last step move with their atoms and go into restart files
  col_force = bonds->add_atom_column(std::string("contact_force:") + id, 3, 0.0);
  const int ntypes = atom->ntypes;
  for (int a = 1; a <= ntypes; a++)
    for (int b = a; b <= ntypes; b++)
      if (body_pair(a, b) && pair->model().bonded(a, b))
        error->all(FLERR,
                   "fix gpd/friction: bodies {} {} are bonded to each other; add 'pair_coeff {} {} none' "
                   "so they touch instead",
                   a, b, a, b);
  if (use_bodies) {
    const bool from_lattice = contact_distance <= 0.0;
    if (from_lattice) contact_distance = domain->lattice ? domain->lattice->xlattice : 0.0;
    if (!(contact_distance > 0.0))
      error->all(FLERR, "fix gpd/friction: give the contact distance of bodies with 'distance d'");
    // candidates reach a lateral offset of kLateralReach d (eq. 28c) within the pair's list
    const double reach = kTouch * contact_distance * std::sqrt(1.0 + gpd::kLateralReach * gpd::kLateralReach);
    if (reach > pair->model().bond_cutoff())
      error->all(FLERR,
                 "fix gpd/friction: contact distance {}{} reaches {} (with the lateral reach of 0.75 d), "
                 "beyond the pair cutoff 2h = {}; use a smaller distance or a larger h",
                 contact_distance,
                 from_lattice ? " (the default: the lattice spacing; after read_restart repeat the lattice "
                                "command or give 'distance d')"
                              : "",
                 reach, pair->model().bond_cutoff());
    neighbor->add_request(this, NeighConst::REQ_FULL);
  } else {
    // particles of one body that never had a bond touch (fragments, debris; theory §4.5):
    // found in the bodies' list, or else in an occasional list built only once cracks exist
    neighbor->add_request(this, NeighConst::REQ_FULL | NeighConst::REQ_OCCASIONAL);
  }
  if (strcmp(update->integrate_style, "verlet") != 0)
    error->all(FLERR, "fix gpd/friction requires run_style verlet");
  // the contact stops the motion predicted from the forces known when it runs: a fix that
  // changes forces later in the step makes it inexact
  if (!fallback && comm->me == 0) {
    bool after = false;
    for (int m = 0; m < modify->nfix; m++) {
      Fix *other = modify->fix[m];
      if (other == this) {
        after = true;
        continue;
      }
      if (after && (modify->fmask[m] & POST_FORCE) && other->id != bonds->fallback_contact_id())
        error->warning(FLERR,
                       "fix gpd/friction {}: fix {} ({}) changes forces after it, which the contact "
                       "does not see; define fix gpd/friction after the fixes that set or add forces",
                       id, other->id, other->style);
    }
  }
  // the fallback contact of fix gpd/damage stays idle while an input's fix gpd/friction exists
  idle = false;
  if (fallback) {
    for (const Fix *other : modify->get_fix_by_style("^gpd/friction"))
      if (other != this && other->id != bonds->fallback_contact_id()) idle = true;
    if (idle)
      for (int i = 0; i < nmax; i++) fcontact[i][0] = fcontact[i][1] = fcontact[i][2] = 0.0;
  }
}

void FixGPDFriction::init_list(int, NeighList *ptr)
{
  list = ptr;
}

/* ----------------------------------------------------------------------
   At the set-up of a run that continues the last step (a following run, or a restart), the
   forces are recomputed at the same positions; the contact forces are those of that step,
   re-applied: computed anew from the full-step velocity they would differ, and the step's
   frictional work would be counted twice. Otherwise (the first run, or after reset_timestep)
   they are computed.
------------------------------------------------------------------------- */

void FixGPDFriction::setup(int vflag)
{
  // the crack-face normals, if fix gpd/damage keeps them (registered at its init, which may
  // come after this fix's): looked up once per run, not per step
  col_face = bonds ? bonds->find_column("face_normal") : -1;
  if (forces_step < 0 || forces_step != update->ntimestep || !bonds || !bonds->created()) {
    post_force(vflag);
    return;
  }
  grow();
  const double *stored = bonds->atom_column(col_force);
  double **f = atom->f;
  const int *mask = atom->mask;
  const int dim = domain->dimension;
  for (int i = 0; i < atom->nlocal; i++)
    for (int d = 0; d < 3; d++) {
      fcontact[i][d] = stored[3 * (size_t) i + d];
      if (d < dim && !(mask[i] & prescribed_bit)) f[i][d] += fcontact[i][d];
    }
}

void FixGPDFriction::post_force(int)
{
  if (!bonds || !bonds->created() || !pair->state().valid) return;
  // nothing to do before the first broken bond or flaw pair unless bodies touch; the
  // fallback contact of fix gpd/damage is idle while a fix gpd/friction of the input exists
  if (idle || (!use_bodies && bonds->broken_total() == 0.0)) {
    nstick = nslip = 0.0;
    forces_step = -1;
    return;
  }
  grow_work();
  const int nlocal = atom->nlocal;
  const int dim = domain->dimension;
  const double dt = update->dt;
  double **v = atom->v;
  double **f = atom->f;
  for (int i = 0; i < nlocal; i++) {
    mass_of[i] = atom->rmass_flag ? atom->rmass[i] : atom->mass[atom->type[i]];
    for (int d = 0; d < 3; d++) vf[i][d] = d < dim ? v[i][d] + dt * f[i][d] / mass_of[i] : 0.0;
  }
  comm_fields.clear();
  comm_fields.add(vf[0], 3, 3);
  comm_fields.add(mass_of, 1, 1);
  comm->forward_comm(this, comm_fields.width());
  // never-bonded neighbours, once cracks exist
  fragments = bonds->broken_total() > 0.0 && list;
  if (fragments) never_bonded_candidates();
  // crack faces: the rate of the sides' deformation from the predicted velocities (eq. 30b)
  if (bonds->broken_total() > 0.0) {
    if (dim == 2)
      face_rates<2>();
    else
      face_rates<3>();
    comm_fields.clear();
    comm_fields.add(fdot[0], 12, dim * dim);
    comm_fields.add(fdot[0] + 9, 12, dim);
    comm->forward_comm(this, comm_fields.width());
  }
  if (use_bodies) {
    if (dim == 2)
      surface_normals<2>();
    else
      surface_normals<3>();
    comm_fields.clear();
    comm_fields.add(normal[0], 4, 4);
    comm->forward_comm(this, comm_fields.width());
  }

  double dwork = 0.0, dstick = 0.0, dslip = 0.0;
  work_pairs.clear();
  for (int pass = 0; pass < 2; pass++) {
    if (dim == 2)
      apply<2>(pass, dwork, dstick, dslip);
    else
      apply<3>(pass, dwork, dstick, dslip);
    if (pass == 0) {
      comm_fields.clear();
      comm_fields.add(ncontact, 1, 1);
      comm->forward_comm(this, comm_fields.width());
    }
  }
  // each particle's contacts are summed first, then added to its force: the set-up of a
  // following run re-applies the same sum (setup())
  const int *mask = atom->mask;
  double *stored = bonds->atom_column(col_force);
  // work of the contact forces over the step, the trapezoid of the last and this step's
  // force over the displacement dt v^{n+1/2} of velocity Verlet (eq. 27b); the set-up is
  // not a step
  double dcontact = 0.0;
  if (!update->setupflag)
    for (int i = 0; i < nlocal; i++) {
      if (mask[i] & prescribed_bit) continue;    // its motion is imposed: the force is not applied
      for (int d = 0; d < dim; d++) dcontact += 0.5 * (stored[3 * (size_t) i + d] + fcontact[i][d]) * v[i][d] * dt;
    }
  for (int i = 0; i < nlocal; i++)
    for (int d = 0; d < 3; d++) {
      if (d < dim && !(mask[i] & prescribed_bit)) f[i][d] += fcontact[i][d];
      stored[3 * (size_t) i + d] = fcontact[i][d];
    }
  forces_step = update->ntimestep;
  // frictional work (eq. 27a): each pair's tangential force on the relative velocity at the
  // step's time, v^{n+1} = (v^{n+1/2} + v^{n+3/2}) / 2, v^{n+3/2} = vf + dt f_contact / m with
  // all contacts (a prescribed particle's velocity is imposed: vf)
  if (!work_pairs.empty() || comm->nprocs > 1) {
    for (int i = 0; i < nlocal; i++) {
      const bool fixed = (mask[i] & prescribed_bit) != 0;
      for (int d = 0; d < dim; d++)
        vf[i][d] = 0.5 * (v[i][d] + vf[i][d] + (fixed ? 0.0 : dt * fcontact[i][d] / mass_of[i]));
    }
    comm_fields.clear();
    comm_fields.add(vf[0], 3, 3);
    comm->forward_comm(this, comm_fields.width());
    for (const WorkPair &p : work_pairs) {
      gpd::Vec<3> ft(p.ft[0], p.ft[1], p.ft[2]), w1 = gpd::Vec<3>::Zero();
      for (int d = 0; d < dim; d++) w1[d] = vf[p.j][d] - vf[p.i][d];
      dwork += gpd::frictional_work<3>(ft, w1, dt);
    }
  }

  double local[4] = {dwork, dstick, dslip, dcontact}, total[4];
  MPI_Allreduce(local, total, 4, MPI_DOUBLE, MPI_SUM, world);
  work += total[0];
  contact_work += total[3];
  nstick = total[1];
  nslip = total[2];
}

/* ----------------------------------------------------------------------
   outward surface normals (eq. 28a), from their intact bonds, of the particles of body types
   that have a particle of another body within reach (the only ones whose normal is used;
   the pair is within reach from both sides, so both ends have their normal)
------------------------------------------------------------------------- */

template <int D> void FixGPDFriction::surface_normals()
{
  const int nlocal = atom->nlocal;
  double **x = atom->x;
  const int *type = atom->type;
  const int ntypes = atom->ntypes;
  const double touch = kTouch * contact_distance;
  const double reachsq = touch * touch * (1.0 + gpd::kLateralReach * gpd::kLateralReach);
  for (int i = 0; i < nlocal; i++) {
    gpd::SurfaceNormal<D> s;
    bool near = false;
    if (body_type[type[i]] && (atom->mask[i] & groupbit) && list) {
      const int *jlist = list->firstneigh[i];
      for (int jj = 0; jj < list->numneigh[i] && !near; jj++) {
        const int j = jlist[jj] & NEIGHMASK;
        if (!body_pair(type[i], type[j])) continue;
        double rsq = 0.0;
        for (int c = 0; c < D; c++) rsq += (x[j][c] - x[i][c]) * (x[j][c] - x[i][c]);
        near = rsq < reachsq;
      }
    }
    if (near) {
      for (int k = 0; k < bonds->bonds_of(i); k++) {
        if (!bonds->intact(i, k)) continue;
        const int j = bonds->partner_index(i, k);
        if (j < 0) continue;
        gpd::Vec<D> d;
        for (int c = 0; c < D; c++) d[c] = x[i][c] - x[j][c];
        s.add(d);
      }
    }
    const gpd::SurfacePoint<D> p = s.point();
    for (int c = 0; c < 3; c++) normal[i][c] = c < D ? p.a[c] : 0.0;
    normal[i][3] = p.sharpness;
  }
}

/* ----------------------------------------------------------------------
   The never-bonded pairs of one body that can touch before the next reneighbouring: within
   their contact distance plus the neighbour skin, of bonded types, and not within the bond
   reach in the reference configuration (those have a bond, intact or broken). Rebuilt once
   per reneighbouring; on an intact body the list is empty. Each particle's candidates are in
   the order of their IDs (the same sum after a list rebuilt at a run's set-up).
------------------------------------------------------------------------- */

void FixGPDFriction::never_bonded_candidates()
{
  if (list_built == neighbor->lastcall) return;
  if (list->occasional) neighbor->build_one(list);
  list_built = neighbor->lastcall;
  const GPDSolidState solid = pair->state();
  const gpd::SolidModel &model = pair->model();
  const int nlocal = atom->nlocal;
  const int dim = domain->dimension;
  double **x = atom->x;
  const int *type = atom->type;
  const int *mask = atom->mask;
  const tagint *tag = atom->tag;
  const double skin = neighbor->skin;
  near_first.assign(nlocal + 1, 0);
  near.clear();
  for (int i = 0; i < nlocal; i++) {
    near_first[i] = (int) near.size();
    if (!(mask[i] & groupbit) || !model.has_material(type[i])) continue;
    const int *jlist = list->firstneigh[i];
    const size_t start = near.size();
    for (int jj = 0; jj < list->numneigh[i]; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      if (!(mask[j] & groupbit) || !model.bonded(type[i], type[j])) continue;
      const double d = dim == 2 ? gpd::fragment_contact_distance<2>(solid.measure[i], solid.measure[j])
                                : gpd::fragment_contact_distance<3>(solid.measure[i], solid.measure[j]);
      double rsq = 0.0;
      for (int c = 0; c < dim; c++) rsq += (x[j][c] - x[i][c]) * (x[j][c] - x[i][c]);
      const double reach = gpd::kTouch * d + skin;
      if (rsq >= reach * reach || rsq == 0.0 || bonds->within_bond_reach(i, j)) continue;
      near.push_back(j);
    }
    std::sort(near.begin() + start, near.end(), [&](int a, int b) { return tag[a] < tag[b]; });
  }
  near_first[nlocal] = (int) near.size();
}

/* ----------------------------------------------------------------------
   Fdot_i = sum_j (v_j - v_i) (x) L_i g_ij from the predicted velocities (the deformation
   gradient of eq. 6 with velocities), for the particles with a broken bond; zero elsewhere
------------------------------------------------------------------------- */

template <int D> void FixGPDFriction::face_rates()
{
  const GPDSolidState solid = pair->state();
  const gpd::BondTable t = bonds->table();
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nlocal; i++) {
    bool face = false;
    for (int k = 0; k < t.bonds(i) && !face; k++) face = !t.intact(i, k);
    if (!face || !solid.has_gradient(i)) {
      gpd::store_block<D>(gpd::Mat<D>::Zero(), fdot[i]);
      for (int d = 0; d < 3; d++) fdot[i][9 + d] = 0.0;
      continue;
    }
    const gpd::Mat<D> L = gpd::load_correction<D>(solid.correction + 9 * (size_t) i);
    double G[D * D];
    gpd::deformation_sum<D>(solid.rows, vf[0], i, G);
    gpd::store_block<D>(gpd::deformation_gradient<D>(gpd::load_block<D>(G), L), fdot[i]);
    const gpd::Vec<D> s = L * Eigen::Map<const gpd::Vec<D>>(gpd::row_gradient_sum<D>(solid.rows, i));
    for (int d = 0; d < 3; d++) fdot[i][9 + d] = d < D ? s[d] : 0.0;
  }
}

/* ----------------------------------------------------------------------
   pass 0 counts each particle's contacts; pass 1 applies eqs. 25-27 with the reduced
   mass shared by max(n_i, n_j) contacts, so a particle pressed into many contacts is not
   over-corrected. Both ends of a pair compute the same force from the same data.
------------------------------------------------------------------------- */

template <int D> void FixGPDFriction::apply(int pass, double &dwork, double &dstick, double &dslip)
{
  using Vec = gpd::Vec<D>;
  const int nlocal = atom->nlocal;
  const double dt = update->dt;
  double **x = atom->x;
  double **f = atom->f;
  const int *mask = atom->mask;
  const int *type = atom->type;
  const tagint *tag = atom->tag;
  const int ntypes = atom->ntypes;
  // body pairs: candidates within the reach of eq. 28c, in contact below the distance
  const double touch = kTouch * contact_distance;
  const double reachsq = touch * touch * (1.0 + gpd::kLateralReach * gpd::kLateralReach);

  auto contact = [&](int i, int j, const Vec &n, const Vec &w, double overlap, double reach, double c_i = 1.0,
                     double c_j = 1.0, const Vec *w_pair = nullptr) {
    // a particle of the prescribed group moves as imposed: it has infinite mass for the pair
    const bool fixed_i = (mask[i] & prescribed_bit) != 0, fixed_j = (mask[j] & prescribed_bit) != 0;
    if (fixed_i && fixed_j) return;
    if (pass == 0) {
      ncontact[i] += 1.0;
      return;
    }
    const double mred =
        gpd::face_contact_mass(mass_of[i], mass_of[j], c_i, c_j, fixed_i, fixed_j, ncontact[i], ncontact[j]);
    const gpd::FrictionLaw &lw = laws(type[i], type[j]);
    // a face pair (w_pair: the particles' own relative velocity) sends its two particles apart
    // no faster than they approach or than its recovery (eq. 30d)
    const double cap = w_pair ? gpd::face_normal_cap<D>(lw, gpd::shared_contact_mass(mass_of[i], mass_of[j], fixed_i,
                                                                                      fixed_j, ncontact[i], ncontact[j]),
                                                        dt, n, w, *w_pair, std::max(0.0, overlap), reach)
                              : std::numeric_limits<double>::infinity();
    // the overlap recovery bounded by reach (eq. 25a); a body pair's is bounded also against a
    // particle of prescribed motion: its gap is measured along surface normals there too (a
    // specimen's corner losing bonds next to a platen's edge was thrown off at 726 m/s); the
    // approach is still stopped
    const auto c = gpd::ideal_plastic_contact<D>(lw, mred, dt, n, w, std::max(0.0, overlap), reach, cap);
    if (c.mode == gpd::ContactMode::Open) return;
    // summed per particle, added to f after all contacts (a prescribed particle's is only
    // reported: its motion is imposed)
    for (int d = 0; d < D; d++) fcontact[i][d] -= c.on_j[d];
    if (tag[i] < tag[j]) {
      if (c.mode == gpd::ContactMode::Stick)
        dstick += 1.0;
      else
        dslip += 1.0;
      // the work is taken once the step's motion is known (post_force)
      const Vec ft = gpd::tangential_force<D>(c, n);
      WorkPair wp{i, j, {0.0, 0.0, 0.0}};
      for (int d = 0; d < D; d++) wp.ft[d] = ft[d];
      work_pairs.push_back(wp);
    }
  };

  for (int i = 0; i < nlocal; i++) {
    if (pass == 0) ncontact[i] = 0.0;
    if (pass == 1) fcontact[i][0] = fcontact[i][1] = fcontact[i][2] = 0.0;
  }
  const GPDSolidState solid = pair->state();
  const gpd::BondTable table = bonds->table();
  const double *faces = col_face >= 0 ? bonds->bond_column(col_face) : nullptr;
  auto relative_velocity = [&](int i, int j) {
    Vec w;
    for (int d = 0; d < D; d++) w[d] = vf[j][d] - vf[i][d];
    return w;
  };
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    // crack faces and flaw pairs (theory §4.4): the face normal and the jump of eqs. 30a-b
    // where a side has a deformation gradient and the face a normal; between two free
    // fragments, or without a normal, the line of centres closing below the reference length
    for (int k = 0; k < bonds->bonds_of(i); k++) {
      if (bonds->intact(i, k)) continue;
      const int j = bonds->partner_index(i, k);
      if (j < 0 || !(mask[j] & groupbit)) continue;
      const gpd::Vec<3> X3 = table.X(i, k);
      const double *Xr = X3.data();
      const Vec X = X3.head<D>();
      const Vec xij = gpd::bond_vector<D>(x[0], i, j);
      const Vec w = relative_velocity(i, j);
      const double r0 = gpd::reference_length(Xr);
      const double *Nr = faces ? faces + 3 * ((size_t) i * bonds->slots() + k) : nullptr;
      gpd::Mat<D> Fbar;
      if (Nr && (Nr[0] != 0.0 || Nr[1] != 0.0 || Nr[2] != 0.0) &&
          gpd::mean_deformation_gradient<D>(solid.template deformation<D>(i), !solid.has_gradient(i),
                                            solid.template deformation<D>(j), !solid.has_gradient(j), Fbar)) {
        gpd::Mat<D> Fbar_dot;
        gpd::mean_deformation_gradient<D>(gpd::load_block<D>(fdot[i]), !solid.has_gradient(i), gpd::load_block<D>(fdot[j]),
                                          !solid.has_gradient(j), Fbar_dot);
        const auto g = gpd::face_geometry<D>(Fbar, Fbar_dot, Eigen::Map<const Vec>(Nr), X, xij, w);
        if (gpd::face_in_contact<D>(g, r0)) {
          // the response of the jump to the pair force (eq. 30c): each side's weight in Fbar
          const double wi = !solid.has_gradient(i) ? 0.0 : !solid.has_gradient(j) ? 1.0 : 0.5, wj = 1.0 - wi;
          const Vec si = Eigen::Map<const Vec>(fdot[i] + 9), sj = Eigen::Map<const Vec>(fdot[j] + 9);
          contact(i, j, g.n, g.rate, -g.gap, kUnbounded, 1.0 - wi * si.dot(X), 1.0 + wj * sj.dot(X), &w);
        }
        continue;
      }
      // along the line of centres the overlap is the elastic shortening the pair had when its
      // bond broke or when both sides became fragments (they lose their stress at once, with
      // the pair still compressed): its recovery is bounded as a body pair's (eq. 25a), or it
      // throws the fragments apart (+7.6 J in 10 steps of a 268 J impact)
      const double rsq = xij.squaredNorm();
      if (gpd::crack_faces_touch(rsq, r0 * r0)) {
        const double r = std::sqrt(rsq);
        contact(i, j, Vec(xij / r), w, r0 - r, r0);
      }
    }
    // separate bodies from the neighbor list, in the order of the partners' IDs: the sum of a
    // particle's contacts does not depend on the order of a list rebuilt at a run's set-up
    if (use_bodies && list) {
      const int *jlist = list->firstneigh[i];
      const int jnum = list->numneigh[i];
      candidates.clear();
      for (int jj = 0; jj < jnum; jj++) {
        const int j = jlist[jj] & NEIGHMASK;
        if (!body_pair(type[i], type[j]) || !(mask[j] & groupbit)) continue;
        double rsq = 0.0;
        for (int d = 0; d < D; d++) rsq += (x[j][d] - x[i][d]) * (x[j][d] - x[i][d]);
        if (rsq < reachsq && rsq > 0.0) candidates.push_back(j);
      }
      std::sort(candidates.begin(), candidates.end(), [&](int a, int b) { return tag[a] < tag[b]; });
      for (const int j : candidates) {
        Vec r;
        for (int d = 0; d < D; d++) r[d] = x[j][d] - x[i][d];
        gpd::SurfacePoint<D> p_i, p_j;
        for (int d = 0; d < D; d++) {
          p_i.a[d] = normal[i][d];
          p_j.a[d] = normal[j][d];
        }
        p_i.sharpness = normal[i][3];
        p_j.sharpness = normal[j][3];
        const auto g = gpd::body_contact_geometry<D>(p_i, p_j, r);
        // the gap of a body pair is measured along surface normals, which can turn at once
        // (a surface particle losing bonds): its overlap recovery is bounded (eq. 25a)
        if (g.gap < touch && g.lateral < gpd::kLateralReach * contact_distance)
          contact(i, j, g.n, relative_velocity(i, j), contact_distance - g.gap, contact_distance);
      }
    }
    // particles of one body that never had a bond (fragments, debris, parts brought together
    // by large motion): the line of centres, at their mean spacing (theory §4.5); in the
    // order of the partners' IDs
    if (fragments) {
      for (int c = near_first[i]; c < near_first[i + 1]; c++) {
        const int j = near[c];
        const Vec xij = gpd::bond_vector<D>(x[0], i, j);
        const double rsq = xij.squaredNorm();
        const double d = gpd::fragment_contact_distance<D>(solid.measure[i], solid.measure[j]);
        if (!gpd::crack_faces_touch(rsq, d * d)) continue;
        const double r = std::sqrt(rsq);
        contact(i, j, Vec(xij / r), relative_velocity(i, j), d - r, kUnbounded);
      }
    }
  }
}

double FixGPDFriction::compute_vector(int n)
{
  if (n == 0) return work;
  if (n == 3) return contact_work;
  return n == 1 ? nstick : nslip;
}

int FixGPDFriction::pack_forward_comm(int n, int *list_, double *buf, int, int *)
{
  return comm_fields.pack(n, list_, buf);
}

void FixGPDFriction::unpack_forward_comm(int n, int first, double *buf)
{
  comm_fields.unpack(n, first, buf);
}

// global state: the work, the last step's contact counts and the step whose contact forces
// the bond store keeps (per atom, column contact_force:ID)
void FixGPDFriction::write_restart(FILE *fp)
{
  if (comm->me == 0) {
    double list[5] = {work, nstick, nslip, (double) forces_step, contact_work};
    int size = 5 * sizeof(double);
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(list, sizeof(double), 5, fp);
  }
}

void FixGPDFriction::restart(char *buf)
{
  const double *list = (const double *) buf;
  work = list[0];
  nstick = list[1];
  nslip = list[2];
  forces_step = (bigint) list[3];
  contact_work = list[4];
}

double FixGPDFriction::memory_usage()
{
  return (double) nmax * 3 * sizeof(double) + (double) nmax_work * 18 * sizeof(double);
}
