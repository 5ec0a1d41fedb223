/* ----------------------------------------------------------------------
   GPD for LAMMPS: General Particle Dynamics for rock fracture (GPL-2.0).
   fix ID group gpd/damage keyword value ...
   Equation numbers refer to doc/theory.rst.
------------------------------------------------------------------------- */

#include "fix_gpd_damage.h"

#include "fix_gpd_bonds.h"
#include "pair_gpd_bond.h"

#include "bond_failure.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "group.h"
#include "memory.h"
#include "modify.h"
#include "update.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <utility>
#include <vector>

using namespace LAMMPS_NS;
using namespace FixConst;

FixGPDDamage::FixGPDDamage(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), weibull(false), weibull_m(0.0), weibull_seed(0),
    force_a(false), softening(false), gf_override(-1.0), comm_area(false), cone_auto(true), cone(0.0), smooth(false), contact(true),
    flaws_applied(false), pair(nullptr), bonds(nullptr), nmax(0), sigma(nullptr),
    damage(nullptr), ndamage(0)
{
  // strength overrides per type: NaN = not given; 'type T' selects the types that the
  // strength keywords after it apply to (all types before any 'type')
  std::array<double, 5> none;
  none.fill(std::numeric_limits<double>::quiet_NaN());
  override.assign(atom->ntypes + 1, none);
  int type_lo = 1, type_hi = atom->ntypes;
  for (double &n : nbroken) n = 0.0;
  nevery = 1;
  const int dim = domain->dimension;

  int iarg = 3;
  auto need = [&](int n, const char *what) {
    if (iarg + n >= narg) error->all(FLERR, "fix gpd/damage: keyword {} needs {}", arg[iarg], what);
  };
  while (iarg < narg) {
    const std::string key = arg[iarg];
    if (key == "every") {
      need(1, "a value");
      nevery = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      if (nevery <= 0) error->all(FLERR, "fix gpd/damage: every must be > 0 (got {})", arg[iarg + 1]);
      iarg += 2;
    } else if (key == "law") {
      need(1, "a value");
      if (strcmp(arg[iarg + 1], "brittle") == 0)
        softening = false;
      else if (strcmp(arg[iarg + 1], "softening") == 0)
        softening = true;
      else
        error->all(FLERR, "fix gpd/damage: unknown law '{}'; available: brittle, softening", arg[iarg + 1]);
      iarg += 2;
    } else if (key == "G_f") {
      need(1, "a value");
      gf_override = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(gf_override > 0.0)) error->all(FLERR, "fix gpd/damage: G_f must be > 0 (got {})", arg[iarg + 1]);
      iarg += 2;
    } else if (key == "contact") {
      need(1, "yes or no");
      contact = utils::logical(FLERR, arg[iarg + 1], false, lmp) == 1;
      iarg += 2;
    } else if (key == "smooth") {
      need(1, "yes or no");
      smooth = utils::logical(FLERR, arg[iarg + 1], false, lmp) == 1;
      iarg += 2;
    } else if (key == "cone") {
      need(1, "an angle in degrees or auto");
      if (strcmp(arg[iarg + 1], "auto") == 0) {
        cone_auto = true;
      } else {
        cone_auto = false;
        const double deg = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
        if (!(deg >= 0.0 && deg <= 90.0))
          error->all(FLERR, "fix gpd/damage: cone must be auto or an angle in [0, 90] degrees (got {})",
                     arg[iarg + 1]);
        cone = deg * M_PI / 180.0;
      }
      iarg += 2;
    } else if (key == "weibull") {
      need(2, "a modulus and a seed");
      weibull = true;
      weibull_m = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      const int seed = utils::inumeric(FLERR, arg[iarg + 2], false, lmp);
      if (!(weibull_m > 0.0)) error->all(FLERR, "fix gpd/damage: Weibull modulus must be > 0");
      if (seed <= 0) error->all(FLERR, "fix gpd/damage: Weibull seed must be a positive integer");
      weibull_seed = (std::uint64_t) seed;
      iarg += 3;
    } else if (key == "flaw") {
      const int nval = dim == 2 ? 4 : 9;
      need(nval, dim == 2 ? "x1 y1 x2 y2" : "cx cy cz ux uy uz vx vy vz");
      double val[9];
      for (int k = 0; k < nval; k++) val[k] = utils::numeric(FLERR, arg[iarg + 1 + k], false, lmp);
      Flaw fl{};
      if (dim == 2) {
        fl.p[0] = val[0];
        fl.p[1] = val[1];
        fl.u[0] = val[2] - val[0];
        fl.u[1] = val[3] - val[1];
        if (fl.u[0] == 0.0 && fl.u[1] == 0.0)
          error->all(FLERR, "fix gpd/damage: flaw from ({},{}) to ({},{}) has zero length", val[0], val[1],
                     val[2], val[3]);
      } else {
        for (int d = 0; d < 3; d++) {
          fl.p[d] = val[d];
          fl.u[d] = val[3 + d];
          fl.v[d] = val[6 + d];
        }
        const double cx = fl.u[1] * fl.v[2] - fl.u[2] * fl.v[1];
        const double cy = fl.u[2] * fl.v[0] - fl.u[0] * fl.v[2];
        const double cz = fl.u[0] * fl.v[1] - fl.u[1] * fl.v[0];
        if (cx == 0.0 && cy == 0.0 && cz == 0.0)
          error->all(FLERR, "fix gpd/damage: flaw rectangle has zero area (its edge vectors are parallel or zero)");
      }
      flaws.push_back(fl);
      iarg += 1 + nval;
    } else if (key == "type") {
      need(1, "an atom type (wildcards allowed)");
      utils::bounds(FLERR, arg[iarg + 1], 1, atom->ntypes, type_lo, type_hi, error);
      iarg += 2;
    } else if (key == "sigma_t" || key == "sigma_c" || key == "m_b" || key == "s" || key == "a") {
      need(1, "a value");
      const int k = key == "sigma_c" ? 0 : key == "m_b" ? 1 : key == "s" ? 2 : key == "a" ? 3 : 4;
      const double val = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (k == 4 && !(val > 0.0)) error->all(FLERR, "fix gpd/damage: sigma_t must be > 0");
      for (int t = type_lo; t <= type_hi; t++) override[t][k] = val;
      iarg += 2;
    } else if (key == "force_a") {
      need(1, "yes or no");
      force_a = utils::logical(FLERR, arg[iarg + 1], false, lmp) == 1;
      iarg += 2;
    } else {
      error->all(FLERR,
                 "fix gpd/damage: unknown keyword '{}'; known: every, law, G_f, cone, smooth, contact, "
                 "weibull, flaw, type, sigma_t, sigma_c, m_b, s, a, force_a",
                 key);
    }
  }

  vector_flag = 1;
  size_vector = 3;
  global_freq = 1;
  extvector = 0;
  peratom_flag = 1;
  size_peratom_cols = 0;
  peratom_freq = 1;    // D_i changes only when bonds are evaluated and migrates with atoms
  maxexchange = 1;
  restart_global = 1;
  comm_forward = 6;
  grow_work();
  FixGPDDamage::grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
}

/* ----------------------------------------------------------------------
   contact yes: frictionless contact on the broken bonds and flaw pairs, so that crack and
   flaw faces do not pass through each other without a fix gpd/friction (which then takes
   over: the automatic one stays idle while another gpd/friction fix exists)
------------------------------------------------------------------------- */

void FixGPDDamage::post_constructor()
{
  if (!contact) return;
  contact_id = std::string(id) + "_CONTACT";
  modify->add_fix(fmt::format("{} {} gpd/friction mu_k 0 automatic {}", contact_id, group->names[igroup], id));
}

FixGPDDamage::~FixGPDDamage()
{
  if (!contact_id.empty() && modify->get_fix_by_id(contact_id)) modify->delete_fix(contact_id);
  atom->delete_callback(id, Atom::GROW);
  memory->destroy(sigma);
  memory->destroy(damage);
}

int FixGPDDamage::setmask()
{
  // PRE_FORCE only for setup_pre_force (flaws cut before the first force evaluation);
  // pre_force itself does nothing
  // POST_FORCE: the cohesive forces of the softening law
  return END_OF_STEP | PRE_FORCE | (softening ? POST_FORCE : 0);
}

void FixGPDDamage::grow_work()
{
  if (atom->nmax <= nmax) return;
  nmax = atom->nmax;
  memory->grow(sigma, nmax, 6, "gpd/damage:sigma");
}

void FixGPDDamage::grow_arrays(int n)
{
  const int old = ndamage;
  memory->grow(damage, n, "gpd/damage:damage");
  for (int i = old; i < n; i++) damage[i] = 0.0;
  ndamage = n;
  vector_atom = damage;
}

void FixGPDDamage::copy_arrays(int i, int j, int)
{
  damage[j] = damage[i];
}

int FixGPDDamage::pack_exchange(int i, double *buf)
{
  buf[0] = damage[i];
  return 1;
}

int FixGPDDamage::unpack_exchange(int nlocal, double *buf)
{
  damage[nlocal] = buf[0];
  return 1;
}

void FixGPDDamage::init()
{
  pair = dynamic_cast<PairGPDBond *>(force->pair_match("^gpd/bond", 0));
  if (!pair) error->all(FLERR, "fix gpd/damage requires pair_style gpd/bond");
  bonds = pair->bond_store();
  if (!bonds) error->all(FLERR, "fix gpd/damage: pair gpd/bond has no bond store yet");

  // Hoek-Brown parameters per type: the pair's material, overridden by the fix keywords
  strength.assign(atom->ntypes + 1, Strength());
  for (int t = 1; t <= atom->ntypes; t++) {
    const gpd::Material *m = pair->material_of_type(t);
    if (!m) continue;
    Strength &st = strength[t];
    const std::array<double, 5> &ov = override[t];
    st.hb.sigma_c = std::isnan(ov[0]) ? m->sigma_c : ov[0];
    st.hb.m_b = std::isnan(ov[1]) ? m->m_b : ov[1];
    st.hb.s = std::isnan(ov[2]) ? m->s : ov[2];
    st.hb.a = std::isnan(ov[3]) ? m->a : ov[3];
    if (!(st.hb.sigma_c > 0.0))
      error->all(FLERR, "fix gpd/damage: sigma_c of type {} must be > 0 (got {})", t, st.hb.sigma_c);
    if (!(st.hb.m_b > 0.0)) error->all(FLERR, "fix gpd/damage: m_b of type {} must be > 0 (got {})", t, st.hb.m_b);
    if (!(st.hb.s >= 0.0 && st.hb.s <= 1.0))
      error->all(FLERR, "fix gpd/damage: s of type {} must lie in [0, 1] (got {})", t, st.hb.s);
    if (!force_a && !(st.hb.a >= 0.5 && st.hb.a <= 0.65))
      error->all(FLERR,
                 "fix gpd/damage: a of type {} must lie in [0.5, 0.65] (got {}); add 'force_a yes' "
                 "to use it anyway",
                 t, st.hb.a);
    if (force_a && !(st.hb.a > 0.0 && st.hb.a < 1.0))
      error->all(FLERR, "fix gpd/damage: a of type {} must lie in (0, 1) (got {})", t, st.hb.a);
    st.sigma_t = !std::isnan(ov[4]) ? ov[4] : (m->sigma_t > 0.0 ? m->sigma_t : st.hb.tensile_limit());
    if (!(st.sigma_t > 0.0))
      error->all(FLERR, "fix gpd/damage: tensile strength of type {} is zero (s = 0): give sigma_t", t);
    st.fracture_energy = gf_override > 0.0 ? gf_override : m->fracture_energy;
    st.youngs = m->youngs;
    if (softening && !(st.fracture_energy > 0.0))
      error->all(FLERR,
                 "fix gpd/damage: law softening needs the fracture energy G_f of type {} (material {} "
                 "gives none): add it to the material file or give G_f",
                 t, m->name);
    // the envelope closes at s sigma_c / m_b: a larger tension cut-off could never be reached
    // on every plane, so it is lowered to the tip (decisions.rst, "tension cut-off")
    if (st.sigma_t > st.hb.tensile_limit()) {
      if (comm->me == 0)
        utils::logmesg(lmp,
                       "fix gpd/damage: type {}: sigma_t {:.6g} is above the Hoek-Brown tip s sigma_c / m_b "
                       "= {:.6g}; the tip is used as the tension cut-off\n",
                       t, st.sigma_t, st.hb.tensile_limit());
      st.sigma_t = st.hb.tensile_limit();
    }

  }

  // the group must contain particles that carry bonds
  bigint mine = 0, total = 0;
  for (int i = 0; i < atom->nlocal; i++)
    if ((atom->mask[i] & groupbit) && pair->has_material(atom->type[i])) ++mine;
  MPI_Allreduce(&mine, &total, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  if (total == 0)
    error->all(FLERR,
               "fix gpd/damage: group {} has no atoms of a type with a material in pair_coeff; use "
               "a group of bonded GPD particles",
               group->names[igroup]);
}

// A bond between two materials takes the strength of the weaker one; equal sigma_c is
// broken by the lower type index, so both ends pick the same parameters.
const FixGPDDamage::Strength &FixGPDDamage::bond_strength(int itype, int jtype) const
{
  if (itype > jtype) std::swap(itype, jtype);
  const Strength &a = strength[itype], &b = strength[jtype];
  return a.hb.sigma_c <= b.hb.sigma_c ? a : b;
}

void FixGPDDamage::setup_pre_force(int)
{
  grow_work();
  if (bonds->created() && !flaws_applied) apply_flaws();
  if (bonds->created()) {
    if (cone_auto) cone = automatic_cone();
    if (comm->me == 0)
      utils::logmesg(lmp, "fix gpd/damage: law {}, cone {:.4g} deg{}\n", softening ? "softening" : "brittle",
                     cone * 180.0 / M_PI, cone_auto ? " (auto)" : "");
  }
  update_damage();
}

/* ----------------------------------------------------------------------
   cone auto (eq. 22d): the largest plane-covering angle of the particles with a full
   support (at least 90 % of the most bonds any particle has). In 3D a deterministic
   sample of about 200 of them (by tag) is used: the covering angle is costly there.
------------------------------------------------------------------------- */

double FixGPDDamage::automatic_cone()
{
  const int nlocal = atom->nlocal;
  const int dim = domain->dimension;
  const int *mask = atom->mask;
  const tagint *tag = atom->tag;
  int np_local = 0, np_max = 0;
  for (int i = 0; i < nlocal; i++)
    if ((mask[i] & groupbit) && pair->has_material(atom->type[i])) np_local = std::max(np_local, bonds->npartner[i]);
  MPI_Allreduce(&np_local, &np_max, 1, MPI_INT, MPI_MAX, world);
  auto qualifies = [&](int i) {
    return (mask[i] & groupbit) && pair->has_material(atom->type[i]) && 10 * bonds->npartner[i] >= 9 * np_max;
  };
  bigint nq_local = 0, nq = 0;
  for (int i = 0; i < nlocal; i++)
    if (qualifies(i)) ++nq_local;
  MPI_Allreduce(&nq_local, &nq, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  const bigint stride = dim == 2 ? 1 : std::max((bigint) 1, nq / 200);
  double worst_local = 0.0, worst = 0.0;
  std::vector<double> dirs;
  for (int i = 0; i < nlocal; i++) {
    if (!qualifies(i) || (stride > 1 && tag[i] % stride != 0)) continue;
    dirs.clear();
    for (int k = 0; k < bonds->npartner[i]; k++)
      for (int d = 0; d < 3; d++) dirs.push_back(bonds->ref[i][3 * k + d]);
    worst_local = std::max(worst_local, gpd::plane_covering_angle(dirs.data(), bonds->npartner[i], dim));
  }
  MPI_Allreduce(&worst_local, &worst, 1, MPI_DOUBLE, MPI_MAX, world);
  return worst;
}



/* ----------------------------------------------------------------------
   Bonds whose reference segment crosses a flaw are created broken (theory §3.4). The
   segment is taken from the lower-tag end, X0_lo -> X0_lo + X_lo,hi, on both sides, so both
   sides test the same numbers.
------------------------------------------------------------------------- */

void FixGPDDamage::apply_flaws()
{
  flaws_applied = true;
  if (flaws.empty()) return;
  bonds->communicate_reference();
  const int dim = domain->dimension;
  const tagint *tag = atom->tag;
  double mine = 0.0;
  for (int i = 0; i < atom->nlocal; i++) {
    for (int k = 0; k < bonds->npartner[i]; k++) {
      if (bonds->omega[i][k] == 0.0) continue;    // already broken: not a flaw pair, not recounted
      const tagint tj = bonds->partner[i][k];
      const double *X = &bonds->ref[i][3 * k];
      double P[3], Q[3];
      if (tag[i] < tj) {
        for (int d = 0; d < 3; d++) {
          P[d] = bonds->x0[i][d];
          Q[d] = P[d] + X[d];
        }
      } else {
        const int j = atom->map(tj);
        if (j < 0) error->one(FLERR, "fix gpd/damage: bond partner {} of atom {} is not known here", tj, tag[i]);
        for (int d = 0; d < 3; d++) {
          P[d] = bonds->x0[j][d];
          Q[d] = P[d] + (-X[d]);
        }
      }
      bool cross = false;
      for (const Flaw &fl : flaws) {
        if (dim == 2) {
          const double B[2] = {fl.p[0] + fl.u[0], fl.p[1] + fl.u[1]};
          cross = gpd::segment_crosses_segment_2d(P, Q, fl.p, B);
        } else {
          cross = gpd::segment_crosses_rectangle_3d(P, Q, fl.p, fl.u, fl.v);
        }
        if (cross) break;
      }
      if (!cross) continue;
      bonds->omega[i][k] = 0.0;
      bonds->bondbits[i][k] |= FixGPDBonds::FLAW;
      bonds->mark_changed(i);
      if (tag[i] < tj) mine += 1.0;
    }
  }
  double total = 0.0;
  MPI_Allreduce(&mine, &total, 1, MPI_DOUBLE, MPI_SUM, world);
  nbroken[2] += total;
  if (comm->me == 0)
    utils::logmesg(lmp, "fix gpd/damage: {} flaw(s) cut {} bonds\n", flaws.size(), (bigint) total);
}

/* ----------------------------------------------------------------------
   onset on every intact bond with both ends in the group (eqs. 21-23); brittle law
------------------------------------------------------------------------- */

void FixGPDDamage::end_of_step()
{
  if (!pair->state_valid()) return;
  evaluate();
  update_damage();
}

void FixGPDDamage::evaluate()
{
  grow_work();
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nlocal; i++) pair->cauchy_stress(i, sigma[i]);    // damaged stress (theory §3.3)
  comm->forward_comm(this);
  if (smooth) {
    // kernel average over the intact support (eq. 21a): exact for a uniform stress, not
    // taken across cracks, and it removes the particle-scale noise of a broken support
    smoothed.resize((size_t) 6 * nlocal);
    const double w0 = pair->kernel_value(0.0);
    for (int i = 0; i < nlocal; i++) {
      double acc[6], wsum = w0 * pair->kernel_measure(i);
      for (int c = 0; c < 6; c++) acc[c] = wsum * sigma[i][c];
      for (int k = 0; k < bonds->npartner[i]; k++) {
        if (bonds->omega[i][k] == 0.0) continue;
        const int j = pair->partner_index(i, k);
        if (j < 0 || !pair->has_material(atom->type[j])) continue;
        const double *X = &bonds->ref[i][3 * k];
        const double w = pair->kernel_value(std::sqrt(X[0] * X[0] + X[1] * X[1] + X[2] * X[2])) *
            pair->kernel_measure(j);
        for (int c = 0; c < 6; c++) acc[c] += w * sigma[j][c];
        wsum += w;
      }
      for (int c = 0; c < 6; c++) smoothed[(size_t) 6 * i + c] = acc[c] / wsum;
    }
    for (int i = 0; i < nlocal; i++)
      for (int c = 0; c < 6; c++) sigma[i][c] = smoothed[(size_t) 6 * i + c];
    comm->forward_comm(this);
  }
  // gauges of the elastic domain (eq. 22e): bonds between particles well inside it are skipped
  const int nall = nlocal + atom->nghost;
  gauge.resize(nall);
  for (int i = 0; i < nall; i++) {
    const int t = atom->type[i];
    gauge[i] = pair->has_material(t) ? gpd::failure_gauge(strength[t].hb, strength[t].sigma_t,
                                                          gpd::from_voigt(Eigen::Map<const gpd::Voigt6>(sigma[i])),
                                                          domain->dimension)
                                     : 0.0;
  }
  // the smallest Weibull factor any bond can have is not bounded: with weibull, the screen
  // uses the bond's own factor, drawn only when the gauges come close

  double **x = atom->x;
  const int *mask = atom->mask;
  const int *type = atom->type;
  const tagint *tag = atom->tag;
  const int dim = domain->dimension;
  const gpd::WeibullScale weibull_scale(weibull ? weibull_m : 1.0);
  double mine[2] = {0.0, 0.0};
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit) || !pair->has_material(type[i])) continue;
    for (int k = 0; k < bonds->npartner[i]; k++) {
      if (bonds->omega[i][k] == 0.0) continue;
      const int j = pair->partner_index(i, k);
      if (j < 0 || !(mask[j] & groupbit) || !pair->has_material(type[j])) continue;
      const bool same_strength = type[i] == type[j];
      const double gmean = 0.5 * (gauge[i] + gauge[j]);
      if (same_strength && !weibull && gmean < SCREEN_MARGIN) continue;
      gpd::Vec3 n(0.0, 0.0, 0.0);
      for (int d = 0; d < dim; d++) n[d] = x[j][d] - x[i][d];
      const double r = n.norm();
      if (r == 0.0) continue;
      n /= r;
      gpd::Voigt6 sv;
      for (int c = 0; c < 6; c++) sv[c] = 0.5 * (sigma[i][c] + sigma[j][c]);
      const Strength &st = bond_strength(type[i], type[j]);
      const double lambda =
          weibull ? weibull_scale(gpd::pair_uniform(weibull_seed, tag[i], bonds->partner[i][k])) : 1.0;
      if (same_strength && gmean < SCREEN_MARGIN * lambda) continue;
      const gpd::PlaneFailure pf = gpd::bond_failure(st.hb, st.sigma_t, lambda, gpd::from_voigt(sv), n, cone, dim);
      if (pf.ratio < 1.0) continue;
      bonds->omega[i][k] = 0.0;
      bonds->bondbits[i][k] |= pf.mode == gpd::Onset::Tension ? FixGPDBonds::BROKEN_TENSION : FixGPDBonds::BROKEN_SHEAR;
      if (softening) {    // the crack opens against a cohesive traction (eqs. 24a-24c)
        bonds->bondbits[i][k] |= FixGPDBonds::COHESIVE;
        bonds->cohesive[i][2 * k] = r;
        bonds->cohesive[i][2 * k + 1] = 0.0;
      }
      bonds->mark_changed(i);
      if (tag[i] < bonds->partner[i][k]) mine[pf.mode == gpd::Onset::Tension ? 0 : 1] += 1.0;
    }
  }
  double total[2];
  MPI_Allreduce(mine, total, 2, MPI_DOUBLE, MPI_SUM, world);
  nbroken[0] += total[0];
  nbroken[1] += total[1];
}

// D_i: kernel-weighted fraction of i's bonds that are broken (flaw pairs included), eq. 24.
void FixGPDDamage::update_damage()
{
  grow_work();
  for (int i = 0; i < atom->nlocal; i++) {
    double wsum = 0.0, wbroken = 0.0;
    for (int k = 0; k < bonds->npartner[i]; k++) {
      const double *X = &bonds->ref[i][3 * k];
      const double w = pair->kernel_value(std::sqrt(X[0] * X[0] + X[1] * X[1] + X[2] * X[2]));
      wsum += w;
      wbroken += (1.0 - bonds->omega[i][k]) * w;
    }
    damage[i] = wsum > 0.0 ? wbroken / wsum : 0.0;
  }
}

/* ----------------------------------------------------------------------
   law softening (theory §3.5, eqs. 24a-24c): a broken bond carries the central cohesive
   force A_ij t(w) while it opens, w = |x_ij| - (length at break); t falls linearly from the
   bond's tensile strength to 0 at w_c,b and unloads towards the origin. A_ij is the bond's
   share of crack area, so the bonds crossing a plane carry sigma_t per unit area at onset,
   and w_c,b makes them dissipate G_f per unit area when the crack opens fully.
------------------------------------------------------------------------- */

void FixGPDDamage::post_force(int)
{
  if (!softening || !bonds->created() || !pair->state_valid()) return;
  // no cohesive bond can exist before the first break (global counts): nothing to scan
  if (nbroken[0] + nbroken[1] == 0.0) return;
  const int nlocal = atom->nlocal;
  const int dim = domain->dimension;
  const int nall = nlocal + atom->nghost;
  area.assign(nall, 0.0);
  // a_i = 2 d V_i / sum_k |X_ik| for atoms with a cohesive bond (eq. 24b)
  for (int i = 0; i < nlocal; i++) {
    bool any = false;
    for (int k = 0; k < bonds->npartner[i] && !any; k++) any = bonds->bondbits[i][k] & FixGPDBonds::COHESIVE;
    if (!any) continue;
    double len = 0.0;
    for (int k = 0; k < bonds->npartner[i]; k++) {
      const double *X = &bonds->ref[i][3 * k];
      len += std::sqrt(X[0] * X[0] + X[1] * X[1] + X[2] * X[2]);
    }
    area[i] = len > 0.0 ? 2.0 * dim * pair->reference_volume(i) / len : 0.0;
  }
  comm_area = true;
  comm->forward_comm(this, 1);
  comm_area = false;

  double **x = atom->x;
  double **f = atom->f;
  const int *type = atom->type;
  const tagint *tag = atom->tag;
  // w_c,b = kappa 2 G_f / sigma_t,b with kappa = 1 / (d <|cos|>): pi/4 in 2D, 2/3 in 3D (eq. 24c)
  const double kappa = dim == 2 ? 0.25 * M_PI : 2.0 / 3.0;
  const gpd::WeibullScale weibull_scale(weibull ? weibull_m : 1.0);
  for (int i = 0; i < nlocal; i++) {
    for (int k = 0; k < bonds->npartner[i]; k++) {
      int &bits = bonds->bondbits[i][k];
      if (!(bits & FixGPDBonds::COHESIVE)) continue;
      const int j = pair->partner_index(i, k);
      if (j < 0) continue;
      double e[3] = {0.0, 0.0, 0.0}, r = 0.0;
      for (int d = 0; d < dim; d++) {
        e[d] = x[j][d] - x[i][d];
        r += e[d] * e[d];
      }
      r = std::sqrt(r);
      if (r == 0.0) continue;
      const Strength &st = bond_strength(type[i], type[j]);
      const double lambda =
          weibull ? weibull_scale(gpd::pair_uniform(weibull_seed, tag[i], bonds->partner[i][k])) : 1.0;
      const double sigma_b = lambda * st.sigma_t;
      const double w_c = kappa * 2.0 * st.fracture_energy / sigma_b;
      double &w_max = bonds->cohesive[i][2 * k + 1];
      const double w = r - bonds->cohesive[i][2 * k];
      double t = 0.0;
      if (w >= w_max) {
        t = sigma_b * std::max(0.0, 1.0 - w / w_c);
        w_max = w;
      } else if (w > 0.0) {
        // towards the origin, but never stiffer than the bond was elastically (stability)
        const double w_e = sigma_b * bonds->cohesive[i][2 * k] / st.youngs;
        t = sigma_b * (1.0 - w_max / w_c) * w / std::max(w_max, w_e);
      }
      if (w_max >= w_c) {
        bits &= ~FixGPDBonds::COHESIVE;    // fully open: a free crack face from now on
        continue;
      }
      const double a_ij = 0.5 * (area[i] + area[j]);
      for (int d = 0; d < dim; d++) f[i][d] += a_ij * t * e[d] / r;
    }
  }
}

double FixGPDDamage::compute_vector(int n)
{
  return nbroken[n];
}

int FixGPDDamage::pack_forward_comm(int n, int *list, double *buf, int, int *)
{
  int m = 0;
  if (comm_area) {
    for (int ii = 0; ii < n; ii++) buf[m++] = area[list[ii]];
    return m;
  }
  for (int ii = 0; ii < n; ii++)
    for (int c = 0; c < 6; c++) buf[m++] = sigma[list[ii]][c];
  return m;
}

void FixGPDDamage::unpack_forward_comm(int n, int first, double *buf)
{
  int m = 0;
  if (comm_area) {
    for (int i = first; i < first + n; i++) area[i] = buf[m++];
    return;
  }
  for (int i = first; i < first + n; i++)
    for (int c = 0; c < 6; c++) sigma[i][c] = buf[m++];
}

void FixGPDDamage::write_restart(FILE *fp)
{
  if (comm->me == 0) {
    double list[4] = {flaws_applied ? 1.0 : 0.0, nbroken[0], nbroken[1], nbroken[2]};
    int size = 4 * sizeof(double);
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(list, sizeof(double), 4, fp);
  }
}

void FixGPDDamage::restart(char *buf)
{
  auto list = (double *) buf;
  flaws_applied = list[0] > 0.5;
  nbroken[0] = list[1];
  nbroken[1] = list[2];
  nbroken[2] = list[3];
}

double FixGPDDamage::memory_usage()
{
  return (double) nmax * 7 * sizeof(double);
}
