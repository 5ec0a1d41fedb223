/* ----------------------------------------------------------------------
   GPD for LAMMPS: General Particle Dynamics for rock fracture (GPL-2.0).
   fix ID group gpd/damage keyword value ...
   Equation numbers refer to doc/theory.rst.
------------------------------------------------------------------------- */

#include "fix_gpd_damage.h"

#include "fix_gpd_bonds.h"
#include "pair_gpd_bond.h"

#include "cohesive.h"
#include "contact.h"
#include "corrected_sph.h"
#include "covering_cone.h"
#include "damage_index.h"
#include "failure.h"
#include "smoothing.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "group.h"
#include "memory.h"
#include "modify.h"
#include "update.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

using namespace LAMMPS_NS;
using namespace FixConst;

FixGPDDamage::FixGPDDamage(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), softening(false), cone_auto(true), cone(0.0), smooth(false), contact(true), screen(true),
    flaws_applied(false), pair(nullptr), bonds(nullptr), col_cohesive(-1), col_release(-1), col_face(-1), damage_stale(0), nmax(0),
    sigma(nullptr), damage(nullptr), ndamage(0), lambda_min(nullptr), mixed(nullptr), lambda_ready(false)
{
  // strength overrides per type: 'type T' selects the types that the strength keywords after
  // it apply to (all types before any 'type')
  overrides.assign(atom->ntypes + 1, gpd::StrengthOverrides());
  int type_lo = 1, type_hi = atom->ntypes;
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
      options.fracture_energy = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(options.fracture_energy > 0.0))
        error->all(FLERR, "fix gpd/damage: G_f must be > 0 (got {})", arg[iarg + 1]);
      if (!gpd::magnitude_problem(options.fracture_energy).empty())
        error->all(FLERR, "fix gpd/damage: G_f {}", gpd::magnitude_problem(options.fracture_energy));
      iarg += 2;
    } else if (key == "contact") {
      need(1, "yes or no");
      contact = utils::logical(FLERR, arg[iarg + 1], false, lmp) == 1;
      iarg += 2;
    } else if (key == "screen") {
      need(1, "yes or no");
      if (strcmp(arg[iarg + 1], "yes") != 0 && strcmp(arg[iarg + 1], "no") != 0)
        error->all(FLERR, "fix gpd/damage: screen must be yes or no (got '{}')", arg[iarg + 1]);
      screen = utils::logical(FLERR, arg[iarg + 1], false, lmp) == 1;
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
      const double m = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      const int seed = utils::inumeric(FLERR, arg[iarg + 2], false, lmp);
      if (!(m > 0.0)) error->all(FLERR, "fix gpd/damage: Weibull modulus must be > 0");
      if (seed <= 0) error->all(FLERR, "fix gpd/damage: Weibull seed must be a positive integer");
      const gpd::WeibullCheck wc = gpd::check_weibull_modulus(m);
      if (wc == gpd::WeibullCheck::Error)
        error->all(FLERR,
                   "fix gpd/damage: Weibull modulus {} is below {}: {:.0f} % of the bonds would get under "
                   "1 % of the mean strength and break at the first load; give m >= {} (rock: about 2 to 20)",
                   arg[iarg + 1], gpd::kWeibullErrorBelow, 100.0 * gpd::weibull_fraction_below(m, 0.01),
                   gpd::kWeibullWarnBelow);
      if (wc == gpd::WeibullCheck::Warn && comm->me == 0)
        error->warning(FLERR,
                       "fix gpd/damage: Weibull modulus {} is below {}: the bond strengths scatter more than "
                       "their mean ({:.1f} % of the bonds are under 1 % of the mean strength and break at "
                       "the first load); rock is about 2 to 20",
                       arg[iarg + 1], gpd::kWeibullWarnBelow, 100.0 * gpd::weibull_fraction_below(m, 0.01));
      heterogeneity = gpd::StrengthHeterogeneity(m, (std::uint64_t) seed);
      iarg += 3;
    } else if (key == "flaw") {
      const int nval = dim == 2 ? 4 : 9;
      need(nval, dim == 2 ? "x1 y1 x2 y2" : "cx cy cz ux uy uz vx vy vz");
      double val[9];
      for (int k = 0; k < nval; k++) val[k] = utils::numeric(FLERR, arg[iarg + 1 + k], false, lmp);
      const gpd::Flaw fl =
          dim == 2 ? gpd::flaw_segment(val[0], val[1], val[2], val[3]) : gpd::flaw_parallelogram(val, val + 3, val + 6);
      const std::string problem = gpd::validate_flaw(fl);
      if (!problem.empty()) error->all(FLERR, "fix gpd/damage: {}", problem);
      flaws.push_back(fl);
      iarg += 1 + nval;
    } else if (key == "type") {
      need(1, "an atom type (wildcards allowed)");
      utils::bounds(FLERR, arg[iarg + 1], 1, atom->ntypes, type_lo, type_hi, error);
      iarg += 2;
    } else if (key == "sigma_t" || key == "sigma_c" || key == "m_b" || key == "s" || key == "a") {
      need(1, "a value");
      const double val = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (key == "sigma_t" && !(val > 0.0)) error->all(FLERR, "fix gpd/damage: sigma_t must be > 0");
      for (int t = type_lo; t <= type_hi; t++) {
        gpd::StrengthOverrides &ov = overrides[t];
        (key == "sigma_c" ? ov.sigma_c : key == "m_b" ? ov.m_b : key == "s" ? ov.s : key == "a" ? ov.a : ov.sigma_t) =
            val;
      }
      iarg += 2;
    } else if (key == "force_a") {
      need(1, "yes or no");
      options.any_a = utils::logical(FLERR, arg[iarg + 1], false, lmp) == 1;
      iarg += 2;
    } else {
      error->all(FLERR,
                 "fix gpd/damage: unknown keyword '{}'; known: every, law, G_f, cone, smooth, contact, "
                 "screen, weibull, flaw, type, sigma_t, sigma_c, m_b, s, a, force_a",
                 key);
    }
  }
  options.need_fracture_energy = softening;

  vector_flag = 1;
  size_vector = 5;
  global_freq = 1;
  extvector = 0;
  peratom_flag = 1;
  size_peratom_cols = 0;
  peratom_freq = 1;    // D_i changes only when bonds are evaluated and migrates with atoms
  maxexchange = 3;
  restart_global = 1;
  comm_forward = 6;
  grow_work();
  FixGPDDamage::grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
}

/* ----------------------------------------------------------------------
   contact yes: frictionless contact on the broken bonds and flaw pairs, so that crack and
   flaw faces do not pass through each other without a fix gpd/friction. The bond store
   records it as the fallback contact, which stays idle while another gpd/friction fix exists.
------------------------------------------------------------------------- */

void FixGPDDamage::post_constructor()
{
  if (!contact) return;
  FixGPDBonds *store = FixGPDBonds::instance(lmp);
  contact_id = std::string(id) + "_CONTACT";
  modify->add_fix(fmt::format("{} {} gpd/friction mu_k 0", contact_id, group->names[igroup]));
  store->set_fallback_contact(contact_id);
}

FixGPDDamage::~FixGPDDamage()
{
  if (!contact_id.empty()) {
    FixGPDBonds *store = FixGPDBonds::find(lmp);
    if (store && store->fallback_contact_id() == contact_id) store->set_fallback_contact("");
    if (modify->get_fix_by_id(contact_id)) modify->delete_fix(contact_id);
  }
  atom->delete_callback(id, Atom::GROW);
  memory->destroy(sigma);
  memory->destroy(damage);
  memory->destroy(lambda_min);
  memory->destroy(mixed);
}

int FixGPDDamage::setmask()
{
  // PRE_FORCE only for setup_pre_force (flaws cut before the first force evaluation); the
  // bond store applies the breaks deferred from the end of the last step in its pre_force
  // POST_FORCE: the cohesive forces of the softening law, also at a run's set-up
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
  memory->grow(lambda_min, n, "gpd/damage:lambda_min");
  memory->grow(mixed, n, "gpd/damage:mixed");
  for (int i = old; i < n; i++) {
    damage[i] = 0.0;
    lambda_min[i] = 0.0;
    mixed[i] = 1.0;
  }
  ndamage = n;
  vector_atom = damage;
}

void FixGPDDamage::copy_arrays(int i, int j, int)
{
  damage[j] = damage[i];
  lambda_min[j] = lambda_min[i];
  mixed[j] = mixed[i];
}

int FixGPDDamage::pack_exchange(int i, double *buf)
{
  buf[0] = damage[i];
  buf[1] = lambda_min[i];
  buf[2] = mixed[i];
  return 3;
}

int FixGPDDamage::unpack_exchange(int nlocal, double *buf)
{
  damage[nlocal] = buf[0];
  lambda_min[nlocal] = buf[1];
  mixed[nlocal] = buf[2];
  return 3;
}

void FixGPDDamage::init()
{
  pair = PairGPDBond::find(lmp);
  if (!pair) error->all(FLERR, "fix gpd/damage requires pair_style gpd/bond");
  pair->request_cauchy_stress();    // the stresses of eq. 21 from the pair's own evaluation
  bonds = FixGPDBonds::find(lmp);
  if (!bonds) error->all(FLERR, "fix gpd/damage: pair gpd/bond has no bond store yet");
  if (modify->get_fix_by_style("^gpd/damage").size() > 1)
    error->all(FLERR, "fix gpd/damage: only one fix gpd/damage may be defined; give all its keywords in one "
                      "command (use 'type T' for per-type strengths)");
  if (softening) {
    col_cohesive = bonds->add_bond_column("cohesive", 2);
    col_release = bonds->add_bond_column("cohesive_release", 1);
  }
  col_face = bonds->add_bond_column("face_normal", 3);
  damage_stale = bonds->add_atom_flag("damage_stale", true);

  // Hoek-Brown parameters per type: the pair's material, overridden by the fix keywords
  const gpd::SolidModel &model = pair->model();
  strength.assign(atom->ntypes + 1, gpd::Strength());
  gauge_terms.assign(atom->ntypes + 1, gpd::GaugeConstants());
  for (int t = 1; t <= atom->ntypes; t++) {
    const gpd::Material *m = model.material_of_type(t);
    if (!m) continue;
    const gpd::StrengthProblem p = gpd::make_strength(*m, overrides[t], options, strength[t]);
    if (!p.ok()) error->all(FLERR, "fix gpd/damage: {} of type {} {}", p.subject, t, p.predicate);
    gauge_terms[t] = gpd::gauge_constants(strength[t].hb, strength[t].sigma_t);
    // the envelope closes at s sigma_c / m_b: a larger tension cut-off could never be reached
    // on every plane, so it is lowered to the tip (decisions.rst, "tension cut-off")
    if (strength[t].capped && comm->me == 0)
      utils::logmesg(lmp,
                     "fix gpd/damage: type {}: sigma_t {:.6g} is above the Hoek-Brown tip s sigma_c / m_b = {:.6g}, "
                     "where the envelope ends; bonds break in tension at the tip, {:.1f} % below sigma_t. This "
                     "matters only where bonds fail in tension (direct tension, Brazilian disc); compressive and "
                     "shear strengths are unchanged. Give sigma_t <= {:.6g} (fix keyword or material file) to "
                     "silence this.\n",
                     t, strength[t].sigma_t_given, strength[t].sigma_t,
                     100.0 * (1.0 - strength[t].sigma_t / strength[t].sigma_t_given), strength[t].sigma_t);
  }

  // the group must contain particles that carry bonds
  bigint mine = 0, total = 0;
  for (int i = 0; i < atom->nlocal; i++)
    if ((atom->mask[i] & groupbit) && model.has_material(atom->type[i])) ++mine;
  MPI_Allreduce(&mine, &total, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  if (total == 0)
    error->all(FLERR,
               "fix gpd/damage: group {} has no atoms of a type with a material in pair_coeff; use "
               "a group of bonded GPD particles",
               group->names[igroup]);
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
    if (screen) screen_bounds();
  }
  update_damage();
}

/* ----------------------------------------------------------------------
   screen yes: the bounds that let evaluate() skip a particle with all its bonds. The factors
   of a bond never change and bonds only break, so the smallest factor of an atom's bonds is
   computed once (a new fix, e.g. after a restart, computes it again); types may have changed
   between runs, so the partners' types are looked at in every set-up. A partner not known
   here counts as one of another type (its bonds are never skipped as a whole).
------------------------------------------------------------------------- */

void FixGPDDamage::screen_bounds()
{
  const int nlocal = atom->nlocal;
  const int *type = atom->type;
  const tagint *tag = atom->tag;
  const gpd::SolidModel &model = pair->model();
  const gpd::BondTable t = bonds->table();
  for (int i = 0; i < nlocal; i++) {
    if (!lambda_ready) {
      double lo = std::numeric_limits<double>::infinity();
      for (int k = 0; k < t.bonds(i); k++) lo = std::min(lo, heterogeneity.factor(tag[i], bonds->partner_tag(i, k)));
      lambda_min[i] = lo;
    }
    bool other = false;
    for (int k = 0; k < t.bonds(i) && !other; k++) {
      if (!t.intact(i, k)) continue;
      const int j = t.partner_of(i, k);
      other = j < 0 || (type[j] != type[i] && model.has_material(type[j]));
    }
    mixed[i] = other ? 1.0 : 0.0;
  }
  lambda_ready = true;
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
  const gpd::SolidModel &model = pair->model();
  int np_local = 0, np_max = 0;
  for (int i = 0; i < nlocal; i++)
    if ((mask[i] & groupbit) && model.has_material(atom->type[i])) np_local = std::max(np_local, bonds->bonds_of(i));
  MPI_Allreduce(&np_local, &np_max, 1, MPI_INT, MPI_MAX, world);
  auto qualifies = [&](int i) {
    return (mask[i] & groupbit) && model.has_material(atom->type[i]) && 10 * bonds->bonds_of(i) >= 9 * np_max;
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
    for (int k = 0; k < bonds->bonds_of(i); k++) {
      double X[3];
      if (bonds->reference_vector(i, k, X)) dirs.insert(dirs.end(), X, X + 3);
    }
    worst_local = std::max(worst_local, gpd::plane_covering_angle(dirs.data(), (int) dirs.size() / 3, dim));
  }
  MPI_Allreduce(&worst_local, &worst, 1, MPI_DOUBLE, MPI_MAX, world);
  return worst;
}

/* ----------------------------------------------------------------------
   Bonds whose reference segment crosses a flaw are created broken (theory §3.4); both ends
   test the segment from the lower-ID end (core/flaw.h).
------------------------------------------------------------------------- */

void FixGPDDamage::apply_flaws()
{
  flaws_applied = true;
  if (flaws.empty()) return;
  // a particle closer than this to a flaw lies on it, and goes to the side of its normal
  const double on_flaw = ON_FLAW * pair->model().settings().h;
  for (size_t f = 0; f < flaws.size(); f++)
    if (gpd::flaw_position_uncertainty(flaws[f]) > 0.1 * on_flaw)
      error->all(FLERR,
                 "fix gpd/damage: flaw {} has end points so far from the origin ({:.3g}) that its position "
                 "is only known to {:.3g}, too coarse to tell on which side of it a particle lies; give "
                 "end points within about {:.3g} of the origin (a flaw only needs to reach past the "
                 "specimen's edges)",
                 f + 1, gpd::flaw_position_uncertainty(flaws[f]) / (8.0 * 2.220446049250313e-16),
                 gpd::flaw_position_uncertainty(flaws[f]), 0.1 * on_flaw / (8.0 * 2.220446049250313e-16));
  const tagint *tag = atom->tag;    // the ghosts' reference positions came with the set-up's neighbouring
  std::vector<double> cut_by(flaws.size(), 0.0);
  for (int i = 0; i < atom->nlocal; i++) {
    for (int k = 0; k < bonds->bonds_of(i); k++) {
      if (!bonds->intact(i, k)) continue;    // already broken: not a flaw pair, not recounted
      const tagint tj = bonds->partner_tag(i, k);
      const bool lower = tag[i] < tj;
      const int j = lower ? i : atom->map(tj);
      if (j < 0) error->one(FLERR, "fix gpd/damage: bond partner {} of atom {} is not known here", tj, tag[i]);
      double P[3], Q[3], X[3];
      if (!bonds->reference_vector(i, k, X))
        error->one(FLERR, "fix gpd/damage: bond partner {} of atom {} is not known here", tj, tag[i]);
      gpd::bond_reference_segment(lower, bonds->reference_position(i), bonds->reference_position(j), X, P, Q);
      const int cut = gpd::first_crossed_flaw(flaws, P, Q, on_flaw);
      if (cut < 0) continue;
      bonds->break_bond(i, k, gpd::BreakReason::Flaw);
      // the closed flaw's faces take its plane as their normal (theory §4.4)
      gpd::flaw_normal(flaws[cut], bonds->writable_bond_column(col_face) + 3 * ((size_t) i * bonds->slots() + k));
      if (lower) cut_by[cut] += 1.0;
    }
  }
  std::vector<double> total(flaws.size(), 0.0);
  MPI_Allreduce(cut_by.data(), total.data(), (int) flaws.size(), MPI_DOUBLE, MPI_SUM, world);
  const double before = bonds->broken(gpd::BreakReason::Flaw);
  bonds->commit_breaks();
  if (comm->me == 0) {
    utils::logmesg(lmp, "fix gpd/damage: {} flaw(s) cut {} bonds\n", flaws.size(),
                   (bigint) (bonds->broken(gpd::BreakReason::Flaw) - before));
    for (size_t f = 0; f < flaws.size(); f++)
      if (total[f] == 0.0)
        error->warning(FLERR,
                       "fix gpd/damage: flaw {} cuts no bond of the group: it lies outside the specimen, "
                       "between particles without a bond across it, or in a part already cut by an "
                       "earlier flaw; check its coordinates (reference configuration, box units)",
                       f + 1);
  }
}

/* ----------------------------------------------------------------------
   onset on every intact bond with both ends in the group (eqs. 21-23)
------------------------------------------------------------------------- */

// the cohesive forces belong to the forces of the set-up, as to those of every step (the
// set-up is not a step: it adds no cohesive work)
void FixGPDDamage::setup(int vflag)
{
  if (!softening) return;
  in_setup = true;
  post_force(vflag);
  in_setup = false;
}

void FixGPDDamage::end_of_step()
{
  if (!pair->state().valid) return;
  evaluate();
  update_damage();
}

/* ----------------------------------------------------------------------
   screen yes, a step with nothing near failure anywhere: every bond evaluate() tests joins two
   particles of the group with material, and can reach onset only if (g_i + g_j) / 2 >=
   lambda_ij >= lambda_min_i (eq. 22e). With B the largest gauge bound of these particles on
   all ranks, no bond can fail if B < 2 margin lambda_min_i - b_i for every particle i (a
   particle with bonds to another type: never). One pass over the local atoms with the pair's
   stresses and one reduction (collective: every rank makes it); no ghost stresses, no gauges,
   no averaged stresses (the step then breaks nothing, exactly as the full test would find).
   With smooth yes the gauge is convex and positively homogeneous, so that of an average with
   positive weights (eq. 21a) is at most the largest gauge averaged: B bounds every averaged
   stress, and the test becomes B < margin lambda_min,i.
------------------------------------------------------------------------- */

// an upper bound of the gauge of a particle of this type with the Cauchy stress `voigt` (0
// without material)
double FixGPDDamage::gauge_bound(int ti, const double *voigt) const
{
  return pair->model().has_material(ti) ? gpd::failure_gauge_bound(gauge_terms[ti], voigt, domain->dimension) : 0.0;
}

bool FixGPDDamage::quiet_step(const GPDSolidState &solid)
{
  const double inf = std::numeric_limits<double>::infinity();
  const int nlocal = atom->nlocal;
  const int *type = atom->type;
  const int *mask = atom->mask;
  const gpd::SolidModel &model = pair->model();
  double mine[2] = {0.0, -inf}, all[2];    // largest bound, minus the smallest room
  for (int i = 0; i < nlocal; i++) {
    const int ti = type[i];
    const bool tested = (mask[i] & groupbit) && model.has_material(ti);
    // smooth yes: a bond is judged by averages (positive weights) of the stresses of
    // particles with material, in the group or not, whose gauges are at most B: the room of
    // particle i is then 2 margin lambda_min,i - B, i.e. B < margin lambda_min,i
    if (!tested && !(smooth && model.has_material(ti))) continue;
    double own[6];
    const double *sv = solid.sigma ? solid.sigma + 6 * (size_t) i : own;
    if (!solid.sigma) solid.cauchy_stress(i, ti, own);    // the pair did not keep them
    const double b = gauge_bound(ti, sv);
    if (!(b <= mine[0])) mine[0] = b > mine[0] ? b : inf;
    if (!tested) continue;
    const double lam = (smooth ? 1.0 : 2.0) * SCREEN_MARGIN * lambda_min[i];
    const double b_own = smooth ? 0.0 : b;
    // room of particle i, less a round-off allowance (a NaN bound leaves none; no bonds: all)
    const double room = mixed[i] != 0.0 ? -inf
        : std::isinf(lam)               ? inf
                                        : lam - b_own - 1e-12 * (std::fabs(lam) + std::fabs(b));
    if (!(-room <= mine[1])) mine[1] = -room > mine[1] ? -room : inf;
  }
  MPI_Allreduce(mine, all, 2, MPI_DOUBLE, MPI_MAX, world);
  return all[0] < -all[1];
}

void FixGPDDamage::evaluate()
{
  grow_work();
  const int nlocal = atom->nlocal;
  const int *type = atom->type;
  const int *mask = atom->mask;
  const GPDSolidState solid = pair->state();
  const gpd::SolidModel &model = pair->model();
  const gpd::BondTable t = bonds->table();
  const int nall = nlocal + atom->nghost;
  const int dim = domain->dimension;
  const bool by_particle = screen && lambda_ready;
  if (by_particle && quiet_step(solid)) {
    break_bridges(solid);
    bonds->commit_breaks();
    return;
  }
  // damaged stress (theory §3.3)
  for (int i = 0; i < nlocal; i++) solid.cauchy_stress(i, type[i], sigma[i]);
  comm_fields.clear();
  comm_fields.add(sigma[0], 6, 6);
  comm->forward_comm(this, comm_fields.width());
  if (smooth) {
    // kernel average over the intact support (eq. 21a): exact for a uniform stress, not
    // taken across cracks, and it removes the particle-scale noise of a broken support
    smoothed.resize((size_t) 6 * nlocal);
    auto carries = [&](int j) { return model.has_material(type[j]); };
    for (int i = 0; i < nlocal; i++)
      gpd::smoothed_stress(t, model.kernel(), sigma[0], solid.measure, i, carries, &smoothed[(size_t) 6 * i]);
    for (int i = 0; i < nlocal; i++)
      for (int c = 0; c < 6; c++) sigma[i][c] = smoothed[(size_t) 6 * i + c];
    comm->forward_comm(this, comm_fields.width());
  }
  // gauges of the elastic domain (eq. 22e): bonds between particles well inside it are skipped
  auto exact_gauge = [&](int i) {
    const int ti = type[i];
    return model.has_material(ti)
        ? gpd::failure_gauge(gauge_terms[ti], gpd::from_voigt(Eigen::Map<const gpd::Voigt6>(sigma[i])), dim)
        : 0.0;
  };
  // screen yes first skips the particles whose bonds all pass the gauge test: the gauge of
  // every partner is at most the largest bound on this rank (local and ghost atoms), every
  // bond's factor at least the particle's smallest. The bounds need no eigen solver; the
  // gauges themselves (< 0: not yet computed) only for the bonds tested one by one
  double b_max = 0.0;
  gauge.resize(nall);
  if (by_particle) {
    bound.resize(nall);
    for (int i = 0; i < nall; i++) {
      bound[i] = gauge_bound(type[i], sigma[i]);
      gauge[i] = -1.0;
    }
    b_max = gpd::largest_gauge(bound.data(), nall);
  } else {
    for (int i = 0; i < nall; i++) gauge[i] = exact_gauge(i);
  }
  auto gauge_of = [&](int i) {
    if (gauge[i] < 0.0) gauge[i] = exact_gauge(i);
    return gauge[i];
  };
  // the smallest Weibull factor any bond can have is not bounded: with weibull, the screen
  // of a bond uses its own factor, drawn only when the gauges come close

  double **x = atom->x;
  const tagint *tag = atom->tag;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit) || !model.has_material(type[i])) continue;
    if (by_particle && mixed[i] == 0.0 && gpd::bonds_screened(bound[i], b_max, lambda_min[i], SCREEN_MARGIN))
      continue;
    const double g_i = gauge_of(i);
    for (int k = 0; k < t.bonds(i); k++) {
      if (!t.intact(i, k)) continue;
      const int j = t.partner_of(i, k);
      if (j < 0 || !(mask[j] & groupbit) || !model.has_material(type[j])) continue;
      const bool same_strength = type[i] == type[j];
      const double gmean = 0.5 * (g_i + gauge_of(j));
      if (same_strength && heterogeneity.uniform() && gmean < SCREEN_MARGIN) continue;
      // the bond direction from the lower to the higher atom ID: both ends test the same
      // planes and find the same failure plane
      const bool lower = tag[i] < bonds->partner_tag(i, k);
      gpd::Vec3 n(0.0, 0.0, 0.0);
      for (int d = 0; d < dim; d++) n[d] = lower ? x[j][d] - x[i][d] : x[i][d] - x[j][d];
      const double r = n.norm();
      if (r == 0.0) continue;
      n /= r;
      gpd::Voigt6 sv;
      for (int c = 0; c < 6; c++) sv[c] = 0.5 * (sigma[i][c] + sigma[j][c]);
      const gpd::Strength &st = gpd::bond_strength(strength[type[i]], type[i], strength[type[j]], type[j]);
      const double lambda = heterogeneity.factor(tag[i], bonds->partner_tag(i, k));
      if (same_strength && gmean < SCREEN_MARGIN * lambda) continue;
      const gpd::PlaneFailure pf = gpd::bond_failure(st.hb, st.sigma_t, lambda, gpd::from_voigt(sv), n, cone, dim);
      if (pf.ratio < 1.0) continue;
      // deferred: the forces of this step stay those the step was integrated with, also when
      // they are recomputed at the set-up of a following run (exact continuation)
      bonds->break_bond(i, k, pf.mode == gpd::Onset::Tension ? gpd::BreakReason::Tension : gpd::BreakReason::Shear,
                        true);
      set_face_normal(solid, i, j, t.slot(i, k), pf.normal);
      if (softening) start_cohesive(t, i, k, r);    // the crack opens against a cohesive traction
    }
  }
  break_bridges(solid);
  bonds->commit_breaks();
}

// law softening: a bond just broken at length r carries a cohesive traction from the next
// step's forces on (eqs. 24a-24c); the energy its break releases is charged to it then (eq. 24e)
void FixGPDDamage::start_cohesive(const gpd::BondTable &t, int i, int k, double r)
{
  bonds->set_bond_bits(i, k, gpd::bond_bits::kCohesive | gpd::bond_bits::kUncharged, 0);
  double *hist = bonds->writable_bond_column(col_cohesive) + 2 * t.slot(i, k);
  hist[0] = r;
  hist[1] = 0.0;
  bonds->writable_bond_column(col_release)[t.slot(i, k)] = 0.0;
}

// law softening, intact bonds across an opening crack (eq. 22f): next to damage (a particle
// with a broken bond at either end), a bond longer than its reference length and than either
// side's deformation makes it, by more than its elastic opening at strength, fails in tension.
// Collective (the damage of the ghosts is communicated into the ghost rows of `damage`, which
// grow_arrays sizes for them); both ends decide from the same data.
void FixGPDDamage::break_bridges(const GPDSolidState &solid)
{
  if (!softening || bonds->broken_total() == 0.0) return;
  comm_fields.clear();
  comm_fields.add(damage, 1, 1);
  comm->forward_comm(this, comm_fields.width());
  if (domain->dimension == 2)
    break_bridges<2>(solid);
  else
    break_bridges<3>(solid);
}

template <int D> void FixGPDDamage::break_bridges(const GPDSolidState &solid)
{
  const int nlocal = atom->nlocal;

  const gpd::BondTable t = bonds->table();
  const gpd::SolidModel &model = pair->model();
  const int *type = atom->type;
  const int *mask = atom->mask;
  const tagint *tag = atom->tag;
  double **x = atom->x;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit) || !model.has_material(type[i])) continue;
    for (int k = 0; k < t.bonds(i); k++) {
      if (!t.intact(i, k) || bonds->pending(i, k)) continue;
      const int j = t.partner_of(i, k);
      if (j < 0 || !(mask[j] & groupbit) || !model.has_material(type[j])) continue;
      if (damage[i] == 0.0 && damage[j] == 0.0) continue;
      const bool free_i = !solid.has_gradient(i), free_j = !solid.has_gradient(j);
      if (free_i && free_j) continue;
      // a free fragment takes the deformation of the other side
      const gpd::Mat<D> Fi = free_i ? solid.deformation<D>(j) : solid.deformation<D>(i);
      const gpd::Mat<D> Fj = free_j ? solid.deformation<D>(i) : solid.deformation<D>(j);
      double X3[3];
      if (!bonds->reference_vector(i, k, X3)) continue;
      gpd::Vec<D> X, xij;
      for (int d = 0; d < D; d++) {
        X[d] = X3[d];
        xij[d] = x[j][d] - x[i][d];
      }
      const gpd::Strength &st = gpd::bond_strength(strength[type[i]], type[i], strength[type[j]], type[j]);
      const double lambda = heterogeneity.factor(tag[i], bonds->partner_tag(i, k));
      if (!gpd::crack_through_bond<D>(Fi, Fj, X, xij, lambda * st.sigma_t, st.youngs)) continue;
      bonds->break_bond(i, k, gpd::BreakReason::Tension, true);
      // the face: normal to the bond, from the lower to the higher atom ID (both ends alike)
      const double r = xij.norm();
      gpd::Vec3 n(0.0, 0.0, 0.0);
      for (int d = 0; d < D; d++) n[d] = (tag[i] < bonds->partner_tag(i, k) ? 1.0 : -1.0) * xij[d] / r;
      set_face_normal(solid, i, j, t.slot(i, k), n);
      start_cohesive(t, i, k, r);
    }
  }
}

// The crack face of a bond that broke: the failure plane the criterion found, pulled back to
// the reference configuration with the mean deformation gradient of the two sides (eq. 30a).
void FixGPDDamage::set_face_normal(const GPDSolidState &solid, int i, int j, size_t slot, const gpd::Vec3 &m)
{
  double *N = bonds->writable_bond_column(col_face) + 3 * slot;
  N[0] = N[1] = N[2] = 0.0;
  if (solid.dim == 2) {
    gpd::Mat<2> Fbar;
    if (!gpd::mean_deformation_gradient<2>(solid.deformation<2>(i), !solid.has_gradient(i),
                                           solid.deformation<2>(j), !solid.has_gradient(j), Fbar))
      Fbar.setIdentity();
    const gpd::Vec<2> NN = gpd::face_reference_normal<2>(Fbar, gpd::Vec<2>(m[0], m[1]));
    N[0] = NN[0];
    N[1] = NN[1];
  } else {
    gpd::Mat3 Fbar;
    if (!gpd::mean_deformation_gradient<3>(solid.deformation<3>(i), !solid.has_gradient(i),
                                           solid.deformation<3>(j), !solid.has_gradient(j), Fbar))
      Fbar.setIdentity();
    const gpd::Vec3 NN = gpd::face_reference_normal<3>(Fbar, m);
    for (int d = 0; d < 3; d++) N[d] = NN[d];
  }
}

// D_i of eq. 24 for the particles whose bonds changed since it was last computed
void FixGPDDamage::update_damage()
{
  const gpd::BondTable t = bonds->table();
  const gpd::Kernel &kernel = pair->model().kernel();
  for (int i = 0; i < atom->nlocal; i++) {
    if (!bonds->flag(i, damage_stale)) continue;
    damage[i] = gpd::broken_fraction(t, i, kernel, true, true);
    bonds->clear_flag(i, damage_stale);
  }
}

/* ----------------------------------------------------------------------
   law softening (theory §3.5, eqs. 24a-24c): the cohesive force of each opening bond
------------------------------------------------------------------------- */

// a bond whose break is still deferred carries the elastic force, not yet the cohesive one
static bool cohesive_now(int bits)
{
  return (bits & gpd::bond_bits::kCohesive) && !(bits & gpd::bond_bits::kPending);
}

void FixGPDDamage::post_force(int)
{
  if (!softening || !bonds->created() || !pair->state().valid) return;
  // no cohesive bond can exist before the first break (global counts): nothing to scan
  if (bonds->broken(gpd::BreakReason::Tension) + bonds->broken(gpd::BreakReason::Shear) == 0.0) return;
  const int nlocal = atom->nlocal;
  const int dim = domain->dimension;
  const int nall = nlocal + atom->nghost;
  const int *type = atom->type;
  const gpd::SolidModel &model = pair->model();
  const gpd::BondTable t = bonds->table();
  area.assign(nall, 0.0);
  // crack-area shares of the atoms with a cohesive bond (eq. 24b)
  for (int i = 0; i < nlocal; i++) {
    bool any = false;
    for (int k = 0; k < t.bonds(i) && !any; k++) any = cohesive_now(t.bits_of(i, k));
    if (!any) continue;
    double len = 0.0;
    for (int k = 0; k < t.bonds(i); k++) len += t.ref_length(i, k);
    const double mass = atom->rmass_flag ? atom->rmass[i] : atom->mass[type[i]];
    area[i] = gpd::crack_area_share(dim, model.volume(mass, type[i]), len);
  }
  // the energy released per bond lost by the atoms whose breaks the pair applied at this
  // step (the same step on every rank), charged to the cohesive budget of those bonds (eq. 24e)
  const double *release = pair->release_per_break(update->ntimestep);
  if (release) {
    release_share.assign(nall, 0.0);
    std::copy(release, release + nlocal, release_share.begin());
  }
  comm_fields.clear();
  comm_fields.add(area.data(), 1, 1);
  // the ghosts' velocities for the opening rate of the cohesive work (without comm_modify vel)
  comm_fields.add(atom->v[0], 3, 3);
  if (release) comm_fields.add(release_share.data(), 1, 1);
  comm->forward_comm(this, comm_fields.width());

  double **x = atom->x;
  double **v = atom->v;
  double **f = atom->f;
  const tagint *tag = atom->tag;
  const double dt = update->dt;
  double *cohesive = bonds->writable_bond_column(col_cohesive);
  double *released = bonds->writable_bond_column(col_release);
  for (int i = 0; i < nlocal; i++) {
    for (int k = 0; k < t.bonds(i); k++) {
      const int bits = t.bits_of(i, k);
      if (!cohesive_now(bits)) continue;
      const int j = t.partner_of(i, k);
      if (j < 0) continue;
      // the first step of its cohesive force: both ends charge the bond with the same energy
      if (bits & gpd::bond_bits::kUncharged) {
        released[t.slot(i, k)] = release ? release_share[i] + release_share[j] : 0.0;
        bonds->set_bond_bits(i, k, 0, gpd::bond_bits::kUncharged);
      }
      double e[3] = {0.0, 0.0, 0.0}, r = 0.0;
      for (int d = 0; d < dim; d++) {
        e[d] = x[j][d] - x[i][d];
        r += e[d] * e[d];
      }
      r = std::sqrt(r);
      if (r == 0.0) continue;
      const gpd::Strength &st = gpd::bond_strength(strength[type[i]], type[i], strength[type[j]], type[j]);
      const gpd::CohesiveLaw law(st.sigma_t, heterogeneity.factor(tag[i], bonds->partner_tag(i, k)),
                                 st.fracture_energy, st.youngs, dim);
      double *hist = &cohesive[2 * t.slot(i, k)];
      gpd::CohesiveState cs{hist[0], hist[1], released[t.slot(i, k)]};
      const double a_ij = 0.5 * (area[i] + area[j]);
      bool fully_open = false;
      const double traction = law.traction(r, cs, a_ij, fully_open);
      hist[1] = cs.w_max;
      if (fully_open) {
        bonds->set_bond_bits(i, k, 0, gpd::bond_bits::kCohesive);    // a free crack face from now on
        continue;
      }
      for (int d = 0; d < dim; d++) f[i][d] += a_ij * traction * e[d] / r;
      // work done on the law as the faces open (the half-step opening rate), once per bond
      if (!in_setup && tag[i] < bonds->partner_tag(i, k)) {
        double rate = 0.0;
        for (int d = 0; d < dim; d++) rate += (v[j][d] - v[i][d]) * e[d] / r;
        cohesive_work_local += a_ij * traction * rate * dt;
      }
    }
  }
}

double FixGPDDamage::compute_vector(int n)
{
  if (n == 3) {    // cohesive work, summed over the ranks (collective, as thermo output is)
    double total = 0.0;
    MPI_Allreduce(&cohesive_work_local, &total, 1, MPI_DOUBLE, MPI_SUM, world);
    return total;
  }
  if (n == 4) return bonds ? bonds->released_energy() : 0.0;    // collective
  // bonds broken in tension, in shear, cut by flaws (the bond store counts them)
  return bonds ? bonds->broken((gpd::BreakReason) n) : 0.0;
}

int FixGPDDamage::pack_forward_comm(int n, int *list, double *buf, int, int *)
{
  return comm_fields.pack(n, list, buf);
}

void FixGPDDamage::unpack_forward_comm(int n, int first, double *buf)
{
  comm_fields.unpack(n, first, buf);
}

// called on every rank: the cohesive work is summed here, and kept by rank 0 on reading
void FixGPDDamage::write_restart(FILE *fp)
{
  double total = 0.0;
  MPI_Allreduce(&cohesive_work_local, &total, 1, MPI_DOUBLE, MPI_SUM, world);
  if (comm->me == 0) {
    double list[2] = {flaws_applied ? 1.0 : 0.0, total};
    int size = 2 * sizeof(double);
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(list, sizeof(double), 2, fp);
  }
}

void FixGPDDamage::restart(char *buf)
{
  const double *list = (const double *) buf;
  flaws_applied = list[0] > 0.5;
  cohesive_work_local = comm->me == 0 ? list[1] : 0.0;
}

double FixGPDDamage::memory_usage()
{
  return (double) nmax * 6 * sizeof(double) + (double) ndamage * 3 * sizeof(double) +
      (double) (smoothed.capacity() + gauge.capacity() + bound.capacity() + area.capacity()) * sizeof(double);
}
