/* ----------------------------------------------------------------------
   GPD for LAMMPS: General Particle Dynamics for rock fracture (GPL-2.0).
   pair_style gpd/bond: corrected SPH over fixed virtual bonds.
   Equation numbers refer to doc/theory.rst.
------------------------------------------------------------------------- */

#include "pair_gpd_bond.h"

#include "fix_gpd_bonds.h"

#include "correction.h"
#include "hourglass.h"
#include "timestep.h"
#include "viscosity.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "update.h"

#include <cmath>
#include <cstring>
#include <dlfcn.h>
#include <fstream>
#include <sstream>

using namespace LAMMPS_NS;

namespace {

enum CommMode { COMM_DEFGRAD, COMM_ASTRESS };

// Directory holding this plugin's shared object, so the shipped potentials/ directory
// beside it is found without any environment variable.
std::string plugin_directory()
{
  Dl_info info;
  if (dladdr(reinterpret_cast<void *>(&plugin_directory), &info) && info.dli_fname) {
    std::string path(info.dli_fname);
    const auto slash = path.rfind('/');
    if (slash != std::string::npos) return path.substr(0, slash);
  }
  return "";
}

bool file_exists(const std::string &path)
{
  std::ifstream in(path);
  return in.good();
}

template <int D> inline gpd::Mat<D> load(const double *a)
{
  return Eigen::Map<const Eigen::Matrix<double, D, D, Eigen::RowMajor>>(a);
}

template <int D> inline void store(const gpd::Mat<D> &m, double *a)
{
  Eigen::Map<Eigen::Matrix<double, D, D, Eigen::RowMajor>> out(a);
  out = m;
}

// L is kept as a full 3x3 row-major block in the bond store; 2D uses its upper-left corner.
template <int D> inline gpd::Mat<D> load_l(const double *a)
{
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(a).topLeftCorner<D, D>();
}

}    // namespace

/* ---------------------------------------------------------------------- */

PairGPDBond::PairGPDBond(LAMMPS *lmp) :
    Pair(lmp), h(0.0), kernel_type(gpd::KernelType::CubicSpline), plane_mode(gpd::PlaneMode::Strain),
    thickness(1.0), c_hourglass(1.0), alpha_viscosity(0.0), dt_safety(0.3), bond_flag(nullptr),
    bonds(nullptr), dt_stable(0.0), state_ready(false), nmax(0), defgrad(nullptr),
    astress(nullptr), volume(nullptr), comm_mode(COMM_DEFGRAD), cache_stamp(-1), cache_nlocal(0),
    cache_slots(0)
{
  single_enable = 0;
  restartinfo = 1;
  manybody_flag = 1;
  no_virial_fdotr_compute = 1;
  comm_forward = 10;    // F (up to 9 values) + fragment flag
}

PairGPDBond::~PairGPDBond()
{
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
    memory->destroy(bond_flag);
  }
  memory->destroy(defgrad);
  memory->destroy(astress);
  memory->destroy(volume);
}

void PairGPDBond::allocate()
{
  allocated = 1;
  const int n = atom->ntypes;
  memory->create(setflag, n + 1, n + 1, "pair:setflag");
  memory->create(cutsq, n + 1, n + 1, "pair:cutsq");
  memory->create(bond_flag, n + 1, n + 1, "pair:bond_flag");
  for (int i = 0; i <= n; i++)
    for (int j = 0; j <= n; j++) {
      setflag[i][j] = 0;
      bond_flag[i][j] = 0;
    }
  material_index.assign(n + 1, -1);
}

/* ----------------------------------------------------------------------
   pair_style gpd/bond h [kernel cubic|wendland] [plane strain|stress] [thickness t]
                        [hourglass c] [viscosity alpha] [safety C]
------------------------------------------------------------------------- */

void PairGPDBond::settings(int narg, char **arg)
{
  if (narg < 1) error->all(FLERR, "Illegal pair_style gpd/bond command: give the smoothing length h");
  h = utils::numeric(FLERR, arg[0], false, lmp);
  if (!(h > 0.0))
    error->all(FLERR, "pair_style gpd/bond: smoothing length h must be > 0 (got {}); bonds reach 2h", arg[0]);

  int iarg = 1;
  while (iarg < narg) {
    const std::string key = arg[iarg];
    if (iarg + 1 >= narg) error->all(FLERR, "pair_style gpd/bond: keyword {} needs a value", key);
    const std::string val = arg[iarg + 1];
    if (key == "kernel") {
      if (!gpd::parse_kernel_type(val, kernel_type))
        error->all(FLERR, "pair_style gpd/bond: unknown kernel '{}'; use cubic or wendland", val);
    } else if (key == "plane") {
      if (val == "strain")
        plane_mode = gpd::PlaneMode::Strain;
      else if (val == "stress")
        plane_mode = gpd::PlaneMode::Stress;
      else
        error->all(FLERR, "pair_style gpd/bond: plane must be 'strain' or 'stress', not '{}'", val);
    } else if (key == "thickness") {
      thickness = utils::numeric(FLERR, val, false, lmp);
      if (!(thickness > 0.0)) error->all(FLERR, "pair_style gpd/bond: thickness must be > 0 (got {})", val);
    } else if (key == "hourglass") {
      c_hourglass = utils::numeric(FLERR, val, false, lmp);
      if (!(c_hourglass >= 0.0))
        error->all(FLERR, "pair_style gpd/bond: hourglass coefficient must be >= 0 (got {})", val);
    } else if (key == "viscosity") {
      alpha_viscosity = utils::numeric(FLERR, val, false, lmp);
      if (!(alpha_viscosity >= 0.0))
        error->all(FLERR, "pair_style gpd/bond: viscosity coefficient must be >= 0 (got {})", val);
    } else if (key == "safety") {
      dt_safety = utils::numeric(FLERR, val, false, lmp);
      if (!(dt_safety > 0.0 && dt_safety <= 1.0))
        error->all(FLERR, "pair_style gpd/bond: safety factor must lie in (0, 1] (got {})", val);
    } else {
      error->all(FLERR,
                 "pair_style gpd/bond: unknown keyword '{}'; known: kernel, plane, thickness, "
                 "hourglass, viscosity, safety",
                 key);
    }
    iarg += 2;
  }
  if (domain->dimension == 3 && plane_mode == gpd::PlaneMode::Stress)
    error->all(FLERR, "pair_style gpd/bond: 'plane stress' applies to dimension 2 only");
  if (domain->dimension == 3 && thickness != 1.0)
    error->all(FLERR, "pair_style gpd/bond: 'thickness' applies to dimension 2 only");
}

/* ----------------------------------------------------------------------
   pair_coeff * * file mat_1 ... mat_ntypes     (NULL: type is not a GPD particle)
   pair_coeff I J none|bond                     (switch virtual bonds off/on for I-J)
------------------------------------------------------------------------- */

void PairGPDBond::coeff(int narg, char **arg)
{
  if (!allocated) allocate();
  const int ntypes = atom->ntypes;

  if (narg == 3 && (strcmp(arg[2], "none") == 0 || strcmp(arg[2], "bond") == 0)) {
    if (materials.empty())
      error->all(FLERR, "pair_coeff {} {} {}: give 'pair_coeff * * <file> <materials>' first", arg[0], arg[1],
                 arg[2]);
    int ilo, ihi, jlo, jhi;
    utils::bounds(FLERR, arg[0], 1, ntypes, ilo, ihi, error);
    utils::bounds(FLERR, arg[1], 1, ntypes, jlo, jhi, error);
    const int flag = strcmp(arg[2], "bond") == 0 ? 1 : 0;
    for (int i = ilo; i <= ihi; i++)
      for (int j = jlo; j <= jhi; j++) {
        bond_flag[i][j] = bond_flag[j][i] = flag;
      }
    return;
  }

  if (narg < 3 || strcmp(arg[0], "*") != 0 || strcmp(arg[1], "*") != 0)
    error->all(FLERR,
               "pair_coeff for gpd/bond must be '* * <material file> <one material per type>' or "
               "'I J none'");
  if (narg - 3 != ntypes)
    error->all(FLERR,
               "pair_coeff * * {}: expected {} material names (one per atom type, NULL for a type "
               "that is not a GPD particle), got {}",
               arg[2], ntypes, narg - 3);

  // rank 0 finds and reads the file; all ranks parse the same text
  const std::string file = arg[2];
  std::string problem, text, where;
  if (comm->me == 0) {
    where = utils::get_potential_file_path(file);
    if (where.empty()) {
      const std::string dir = plugin_directory();
      if (!dir.empty() && file_exists(dir + "/potentials/" + file)) where = dir + "/potentials/" + file;
    }
    if (where.empty()) {
      problem = fmt::format("pair_coeff: cannot find material file '{}': looked in the current "
                            "directory, $LAMMPS_POTENTIALS and the package's potentials/ directory; "
                            "give a correct path",
                            file);
    } else {
      const std::string units = utils::get_potential_units(where, "gpd/bond material");
      if (units.empty())
        problem = fmt::format("pair_coeff: material file '{}' has no 'UNITS:' tag in its first line; "
                              "add e.g. '# DATE: ... UNITS: si' as line 1",
                              where);
      else if (units != update->unit_style)
        problem = fmt::format("pair_coeff: material file '{}' is written in '{}' units but the input "
                              "uses 'units {}'; use a file in {} units or change the units command",
                              where, units, update->unit_style, update->unit_style);
      else {
        std::ifstream in(where);
        std::stringstream all;
        all << in.rdbuf();
        text = all.str();
      }
    }
  }
  int len = (int) problem.size();
  MPI_Bcast(&len, 1, MPI_INT, 0, world);
  problem.resize(len);
  MPI_Bcast(&problem[0], len, MPI_CHAR, 0, world);
  if (!problem.empty()) error->all(FLERR, problem);
  len = (int) text.size();
  MPI_Bcast(&len, 1, MPI_INT, 0, world);
  text.resize(len);
  MPI_Bcast(&text[0], len, MPI_CHAR, 0, world);

  std::vector<gpd::Material> library;
  std::istringstream lines(text);
  std::string line;
  int lineno = 0;
  while (std::getline(lines, line)) {
    ++lineno;
    const auto words = gpd::split_material_line(line);
    if (words.empty()) continue;
    gpd::Material m;
    const std::string msg = gpd::parse_material_words(words, m);
    if (!msg.empty()) error->all(FLERR, "pair_coeff: material file '{}' line {}: {}", file, lineno, msg);
    for (const auto &other : library)
      if (other.name == m.name)
        error->all(FLERR, "pair_coeff: material file '{}' defines '{}' twice", file, m.name);
    library.push_back(m);
  }

  materials.clear();
  material_index.assign(ntypes + 1, -1);
  for (int t = 1; t <= ntypes; t++) {
    const std::string name = arg[2 + t];
    if (name == "NULL") continue;
    int found = -1;
    for (size_t k = 0; k < library.size(); k++)
      if (library[k].name == name) found = (int) k;
    if (found < 0) {
      std::string known;
      for (const auto &m : library) known += (known.empty() ? "" : ", ") + m.name;
      error->all(FLERR, "pair_coeff: material '{}' (atom type {}) is not in '{}'; it defines: {}", name, t,
                 file, known);
    }
    int idx = -1;
    for (size_t k = 0; k < materials.size(); k++)
      if (materials[k].name == name) idx = (int) k;
    if (idx < 0) {
      materials.push_back(library[found]);
      idx = (int) materials.size() - 1;
    }
    material_index[t] = idx;
  }
  for (int i = 1; i <= ntypes; i++)
    for (int j = 1; j <= ntypes; j++) {
      setflag[i][j] = 1;
      bond_flag[i][j] = (material_index[i] >= 0 && material_index[j] >= 0) ? 1 : 0;
    }
}

bool PairGPDBond::bonded(int itype, int jtype) const
{
  return bond_flag && bond_flag[itype][jtype] && material_index[itype] >= 0 && material_index[jtype] >= 0;
}

const gpd::Material *PairGPDBond::material_of_type(int itype) const
{
  const int k = material_index[itype];
  return k >= 0 ? &materials[k] : nullptr;
}

/* ---------------------------------------------------------------------- */

void PairGPDBond::init_style()
{
  if (!atom->tag_enable) error->all(FLERR, "pair_style gpd/bond requires atom IDs (atom_modify id yes)");
  if (atom->map_style == Atom::MAP_NONE)
    error->all(FLERR,
               "pair_style gpd/bond requires an atom map: add 'atom_modify map array' (or 'map yes') "
               "before the simulation box is created");
  if (domain->triclinic) error->all(FLERR, "pair_style gpd/bond does not support triclinic boxes");
  if (materials.empty())
    error->all(FLERR, "pair_style gpd/bond: no materials; give 'pair_coeff * * <file> <materials>'");
  if (!atom->rmass_flag)
    for (int t = 1; t <= atom->ntypes; t++)
      if (material_index[t] >= 0 && !atom->mass_setflag[t])
        error->all(FLERR, "pair_style gpd/bond: set the mass of atom type {} (particle volume is m/rho)", t);
  if (alpha_viscosity > 0.0 && !comm->ghost_velocity)
    error->all(FLERR, "pair_style gpd/bond viscosity needs ghost velocities: add 'comm_modify vel yes'");

  kernel = std::make_unique<gpd::Kernel>(kernel_type, domain->dimension, h);
  elastic.clear();
  wave_speed.clear();
  for (const auto &m : materials) {
    elastic.push_back(gpd::elastic_constants(m, domain->dimension, plane_mode));
    wave_speed.push_back(gpd::p_wave_speed(m, domain->dimension, plane_mode));
  }

  bonds = dynamic_cast<FixGPDBonds *>(modify->get_fix_by_id("GPD_BONDS"));
  if (!bonds) bonds = dynamic_cast<FixGPDBonds *>(modify->add_fix("GPD_BONDS all GPD_BONDS"));
  if (!bonds) error->all(FLERR, "pair_style gpd/bond: could not create its bond store fix");
  cache_stamp = -1;
  // no perpetual neighbor list: bonded work walks the bond lists (the bond store asks for
  // an occasional list once, to create the bonds)
}

double PairGPDBond::init_one(int i, int j)
{
  if (!setflag[i][j])
    error->all(FLERR,
               "pair_style gpd/bond: atom type {} has no material; give 'pair_coeff * * <file> "
               "<one material per type>'",
               setflag[i][i] ? j : i);
  return 2.0 * h;
}

/* ----------------------------------------------------------------------
   stable time step, eq. (15), reported at every run setup
------------------------------------------------------------------------- */

void PairGPDBond::setup()
{
  double cp = 0.0;
  for (const double c : wave_speed) cp = std::max(cp, c);
  double vmax_local = 0.0;
  double **v = atom->v;
  for (int i = 0; i < atom->nlocal; i++)
    vmax_local = std::max(vmax_local, v[i][0] * v[i][0] + v[i][1] * v[i][1] + v[i][2] * v[i][2]);
  double vmax = 0.0;
  MPI_Allreduce(&vmax_local, &vmax, 1, MPI_DOUBLE, MPI_MAX, world);
  vmax = std::sqrt(vmax);
  // the hourglass springs stiffen the non-affine modes: cp * sqrt(1 + c/4) (eq. 15)
  dt_stable = gpd::stable_time_step(dt_safety, h, cp * std::sqrt(1.0 + 0.25 * c_hourglass), vmax);
  if (comm->me == 0)
    utils::logmesg(lmp,
                   "pair gpd/bond: h = {:.6g}, kernel {}, c_p = {:.6g}, |v|max = {:.6g}, stable "
                   "time step {:.6g} (safety {}), timestep {:.6g}\n",
                   h, gpd::kernel_name(kernel_type), cp, vmax, dt_stable, dt_safety, update->dt);
  if (update->dt > dt_stable)
    error->warning(FLERR, "pair gpd/bond: timestep {:.6g} exceeds the stable time step {:.6g}; reduce it",
                   update->dt, dt_stable);
}

/* ---------------------------------------------------------------------- */

double PairGPDBond::thickness_factor() const
{
  return domain->dimension == 2 ? thickness : 1.0;
}

// Kernel measure of a particle: its volume in 3D, its area V/t in 2D, where the mass is
// that of a slab of the given thickness t (decisions.rst).
double PairGPDBond::particle_volume(int i) const
{
  const int t = atom->type[i];
  const int k = material_index[t];
  if (k < 0) return 0.0;
  const double m = atom->rmass_flag ? atom->rmass[i] : atom->mass[t];
  return m / (materials[k].density * thickness_factor());
}

void PairGPDBond::grow_work_arrays()
{
  if (atom->nmax <= nmax) return;
  nmax = atom->nmax;
  memory->destroy(defgrad);
  memory->destroy(astress);
  memory->destroy(volume);
  memory->create(defgrad, nmax, 10, "pair:gpd_defgrad");
  memory->create(astress, nmax, 9, "pair:gpd_astress");
  memory->create(volume, nmax, "pair:gpd_volume");
  cache_stamp = -1;
}

// Partner local indices (closest image), g_ij and k_ij: valid until the next reneighbor.
void PairGPDBond::rebuild_cache(int dim)
{
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  const int slots = bonds->maxbond;
  for (int i = 0; i < nall; i++) volume[i] = particle_volume(i);

  bond_j.assign((size_t) nlocal * slots, -1);
  bond_g.assign((size_t) nlocal * slots * dim, 0.0);
  bond_k.assign((size_t) nlocal * slots, 0.0);
  const tagint *tag = atom->tag;
  const int *type = atom->type;
  for (int i = 0; i < nlocal; i++) {
    const int n = bonds->npartner[i];
    for (int k = 0; k < n; k++) {
      int j = atom->map(bonds->partner[i][k]);
      if (j < 0) {
        if (bonds->omega[i][k] > 0.0)
          error->one(FLERR,
                     "pair gpd/bond: bond partner {} of atom {} is not known on this processor (the "
                     "bond is longer than the ghost cutoff): if the run is stable, increase "
                     "'comm_modify cutoff' or the neighbor skin; if it blew up, reduce the timestep "
                     "(stable step {:.6g})",
                     bonds->partner[i][k], tag[i], dt_stable);
        continue;
      }
      j = domain->closest_image(i, j);
      const size_t s = (size_t) i * slots + k;
      bond_j[s] = j;
      const double *X = &bonds->ref[i][3 * k];
      double r0 = 0.0;
      for (int d = 0; d < dim; d++) r0 += X[d] * X[d];
      r0 = std::sqrt(r0);
      const double dWdr = kernel->derivative(r0);
      for (int d = 0; d < dim; d++) bond_g[s * dim + d] = volume[j] * dWdr * X[d] / r0;
      const gpd::Material *mi = material_of_type(type[i]);
      const gpd::Material *mj = material_of_type(type[j]);
      if (mi && mj)
        bond_k[s] = thickness_factor() *
            gpd::hourglass_stiffness(c_hourglass, mi->youngs, mj->youngs, volume[i], volume[j],
                                     kernel->value(r0), r0);
    }
  }
  cache_nlocal = nlocal;
  cache_slots = slots;
  cache_stamp = bonds->topology_stamp;
}

// L_i = M_i^-1 for particles whose bonds changed (eq. 4); the rest keep theirs.
template <int D> void PairGPDBond::update_corrections()
{
  const int nlocal = atom->nlocal;
  const int slots = cache_slots;
  for (int i = 0; i < nlocal; i++) {
    int &st = bonds->state[i];
    if (!(st & FixGPDBonds::CORRECTION_STALE)) continue;
    gpd::Mat<D> M = gpd::Mat<D>::Zero();
    double wsum = 0.0, wdamaged = 0.0;    // fracture damage D_i^f, eq. (26): flaw faces excluded
    for (int k = 0; k < bonds->npartner[i]; k++) {
      if (!(bonds->bondbits[i][k] & FixGPDBonds::FLAW)) {
        const double *Xr = &bonds->ref[i][3 * k];
        const double w = kernel->value(std::sqrt(Xr[0] * Xr[0] + Xr[1] * Xr[1] + Xr[2] * Xr[2]));
        wsum += w;
        wdamaged += (1.0 - bonds->omega[i][k]) * w;
      }
      const size_t s = (size_t) i * slots + k;
      if (bond_j[s] < 0) continue;
      const gpd::Vec<D> g = Eigen::Map<const gpd::Vec<D>>(&bond_g[s * D]);
      const gpd::Vec<D> X = Eigen::Map<const gpd::Vec<D>>(&bonds->ref[i][3 * k]);
      gpd::add_to_shape_matrix<D>(M, bonds->omega[i][k], g, X);
    }
    gpd::Mat<D> L;
    const bool ok = has_material(atom->type[i]) && gpd::correction_from_shape<D>(M, L);
    if (!ok) L.setZero();
    Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> Lfull(bonds->lcorr[i]);
    Lfull.setZero();
    Lfull.topLeftCorner<D, D>() = L;
    // stiffness factor g_i = 1 - D_i^f of the damaged law (eq. 10c)
    bonds->stiffness[i] = wsum > 0.0 ? std::max(0.0, 1.0 - wdamaged / wsum) : 1.0;
    st &= ~FixGPDBonds::CORRECTION_STALE;
    if (ok)
      st &= ~FixGPDBonds::FRAGMENT;
    else
      st |= FixGPDBonds::FRAGMENT;
  }
}

/* ---------------------------------------------------------------------- */

void PairGPDBond::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  state_ready = false;
  if (!bonds || !bonds->created()) return;
  if (domain->dimension == 2)
    compute_dim<2>(eflag, vflag);
  else
    compute_dim<3>(eflag, vflag);
  state_ready = true;
}

template <int D> void PairGPDBond::compute_dim(int /*eflag*/, int /*vflag*/)
{
  using Vec = gpd::Vec<D>;
  using Mat = gpd::Mat<D>;
  constexpr int DD = D * D;

  grow_work_arrays();
  if (cache_stamp != bonds->topology_stamp || cache_nlocal != atom->nlocal || cache_slots != bonds->maxbond)
    rebuild_cache(D);
  update_corrections<D>();

  double **x = atom->x;
  double **v = atom->v;
  double **f = atom->f;
  const int *type = atom->type;
  const int nlocal = atom->nlocal;
  const int slots = cache_slots;
  const int *npartner = bonds->npartner;
  double **ref = bonds->ref;
  double **omega = bonds->omega;

  // pass 1: deformation gradient, eq. (6); fragments and non-GPD particles carry F = I
  for (int i = 0; i < nlocal; i++) {
    double *Fi = defgrad[i];
    const bool frag = !has_material(type[i]) || (bonds->state[i] & FixGPDBonds::FRAGMENT);
    if (frag) {
      store<D>(Mat::Identity(), Fi);
      Fi[DD] = 1.0;
      continue;
    }
    const Vec xi = Eigen::Map<const Vec>(x[i]);
    Mat G = Mat::Zero();
    for (int k = 0; k < npartner[i]; k++) {
      const size_t s = (size_t) i * slots + k;
      const int j = bond_j[s];
      if (j < 0 || omega[i][k] == 0.0) continue;
      const Vec xij = Eigen::Map<const Vec>(x[j]) - xi;
      gpd::add_to_deformation_sum<D>(G, omega[i][k], xij, Eigen::Map<const Vec>(&bond_g[s * D]));
    }
    const Mat F = gpd::deformation_gradient<D>(G, load_l<D>(bonds->lcorr[i]));
    if (!F.allFinite())
      error->one(FLERR,
                 "pair gpd/bond: non-finite deformation gradient at atom {} on step {}: the run is "
                 "unstable; reduce the timestep (stable step {:.6g})",
                 atom->tag[i], update->ntimestep, dt_stable);
    store<D>(F, Fi);
    Fi[DD] = 0.0;
  }
  comm_mode = COMM_DEFGRAD;
  comm->forward_comm(this, DD + 1);

  // pass 2: stress P (eq. 9) and hourglass stress (eq. 13) -> A = (P + P_hg) L
  for (int i = 0; i < nlocal; i++) {
    double *Ai = astress[i];
    if (defgrad[i][DD] != 0.0) {
      store<D>(Mat::Zero(), Ai);
      continue;
    }
    const Mat Fi = load<D>(defgrad[i]);
    const int mat = material_index[type[i]];
    Mat P;
    double w = 0.0;
    gpd::svk_piola<D>(Fi, elastic[mat], P, w, bonds->stiffness[i]);
    const Vec xi = Eigen::Map<const Vec>(x[i]);
    Mat Q = Mat::Zero();
    Vec fhg = Vec::Zero();
    double ehg = 0.0;
    for (int k = 0; k < npartner[i]; k++) {
      const size_t s = (size_t) i * slots + k;
      const int j = bond_j[s];
      if (j < 0 || omega[i][k] == 0.0 || bond_k[s] == 0.0 || defgrad[j][DD] != 0.0) continue;
      const Vec X = Eigen::Map<const Vec>(&ref[i][3 * k]);
      const Vec xij = Eigen::Map<const Vec>(x[j]) - xi;
      const Vec e = gpd::hourglass_error<D>(xij, X, Fi, load<D>(defgrad[j]));
      const double kw = omega[i][k] * bond_k[s];
      Q.noalias() += kw * e * X.transpose();
      ehg += 0.25 * kw * e.squaredNorm();    // each bond is seen from both ends
      // the direct hourglass bond force k e (eq. 12) is applied here, where e is known
      const Vec fij = kw * e;
      fhg += fij;
      if (vflag_either) tally_bond_virial<D>(i, xij, fij);
    }
    for (int d = 0; d < D; d++) f[i][d] += fhg[d];
    const double Vi = thickness_factor() * volume[i];
    P -= Q / (2.0 * Vi);
    store<D>(P * load_l<D>(bonds->lcorr[i]), Ai);
    if (eflag_either) {
      const double e = Vi * w + ehg;
      if (eflag_global) eng_vdwl += e;
      if (eflag_atom) eatom[i] += e;
    }
  }
  comm_mode = COMM_ASTRESS;
  comm->forward_comm(this, DD);

  // pass 3: pairwise antisymmetric bond forces, eq. (11), hourglass (eq. 12), viscosity (eq. 16)
  for (int i = 0; i < nlocal; i++) {
    if (!has_material(type[i])) continue;
    const Vec xi = Eigen::Map<const Vec>(x[i]);
    const Mat Ai = load<D>(astress[i]);
    const double Vi = thickness_factor() * volume[i];
    const int mat_i = material_index[type[i]];
    const gpd::Material &mi = materials[mat_i];
    Vec fi = Vec::Zero();
    for (int k = 0; k < npartner[i]; k++) {
      const size_t s = (size_t) i * slots + k;
      const int j = bond_j[s];
      const double om = omega[i][k];
      if (j < 0 || om == 0.0) continue;
      const Vec g = Eigen::Map<const Vec>(&bond_g[s * D]);
      const Vec xij = Eigen::Map<const Vec>(x[j]) - xi;
      Vec fij = gpd::stress_bond_force<D>(om, Vi, Ai, load<D>(astress[j]), g);
      if (alpha_viscosity > 0.0) {
        const int mat_j = material_index[type[j]];
        const double rho = 0.5 * (mi.density + materials[mat_j].density);
        const double c = 0.5 * (wave_speed[mat_i] + wave_speed[mat_j]);
        const Vec vij = Eigen::Map<const Vec>(v[j]) - Eigen::Map<const Vec>(v[i]);
        fij += gpd::viscous_bond_force<D>(alpha_viscosity, rho, c, h, om, Vi, g.norm(), xij, vij);
      }
      fi += fij;
      if (vflag_either) tally_bond_virial<D>(i, xij, fij);
    }
    for (int d = 0; d < D; d++) f[i][d] += fi[d];
  }
}

// pair virial (x_i - x_j) (x) f_i of a bond, shared half by each end (theory §2.8)
template <int D> void PairGPDBond::tally_bond_virial(int i, const gpd::Vec<D> &xij, const gpd::Vec<D> &fij)
{
  double vv[6] = {0, 0, 0, 0, 0, 0};
  vv[0] = -0.5 * xij[0] * fij[0];
  vv[1] = -0.5 * xij[1] * fij[1];
  vv[3] = -0.5 * xij[0] * fij[1];
  if constexpr (D == 3) {
    vv[2] = -0.5 * xij[2] * fij[2];
    vv[4] = -0.5 * xij[0] * fij[2];
    vv[5] = -0.5 * xij[1] * fij[2];
  }
  if (vflag_global)
    for (int c = 0; c < 6; c++) virial[c] += vv[c];
  if (vflag_atom)
    for (int c = 0; c < 6; c++) vatom[i][c] += vv[c];
}

template void PairGPDBond::compute_dim<2>(int, int);
template void PairGPDBond::compute_dim<3>(int, int);

/* ---------------------------------------------------------------------- */

int PairGPDBond::pack_forward_comm(int n, int *list, double *buf, int, int *)
{
  const int D = domain->dimension;
  int m = 0;
  if (comm_mode == COMM_DEFGRAD) {
    const int w = D * D + 1;
    for (int ii = 0; ii < n; ii++) {
      const double *src = defgrad[list[ii]];
      for (int c = 0; c < w; c++) buf[m++] = src[c];
    }
  } else {
    const int w = D * D;
    for (int ii = 0; ii < n; ii++) {
      const double *src = astress[list[ii]];
      for (int c = 0; c < w; c++) buf[m++] = src[c];
    }
  }
  return m;
}

void PairGPDBond::unpack_forward_comm(int n, int first, double *buf)
{
  const int D = domain->dimension;
  const int last = first + n;
  int m = 0;
  if (comm_mode == COMM_DEFGRAD) {
    const int w = D * D + 1;
    for (int i = first; i < last; i++)
      for (int c = 0; c < w; c++) defgrad[i][c] = buf[m++];
  } else {
    const int w = D * D;
    for (int i = first; i < last; i++)
      for (int c = 0; c < w; c++) astress[i][c] = buf[m++];
  }
}

/* ---------------------------------------------------------------------- */

void PairGPDBond::deformation_gradient(int i, double F[9]) const
{
  const int D = domain->dimension;
  for (int c = 0; c < 9; c++) F[c] = 0.0;
  F[8] = 1.0;
  for (int a = 0; a < D; a++)
    for (int b = 0; b < D; b++) F[3 * a + b] = defgrad[i][D * a + b];
}

void PairGPDBond::cauchy_stress(int i, double sigma[6]) const
{
  for (int c = 0; c < 6; c++) sigma[c] = 0.0;
  const int D = domain->dimension;
  if (defgrad[i][D * D] != 0.0) return;    // fragment or not a GPD particle
  const auto &c = elastic[material_index[atom->type[i]]];
  const double g = bonds->stiffness[i];
  gpd::Mat3 s;
  if (D == 2)
    s = gpd::svk_cauchy<2>(load<2>(defgrad[i]), c, g);
  else
    s = gpd::svk_cauchy<3>(load<3>(defgrad[i]), c, g);
  const gpd::Voigt6 vgt = gpd::to_voigt(s);
  for (int k = 0; k < 6; k++) sigma[k] = vgt[k];
}

double PairGPDBond::reference_volume(int i) const
{
  return thickness_factor() * particle_volume(i);
}

int PairGPDBond::intact_bonds(int i) const
{
  int n = 0;
  for (int k = 0; k < bonds->npartner[i]; k++)
    if (bonds->omega[i][k] > 0.0) ++n;
  return n;
}

bool PairGPDBond::is_fragment(int i) const
{
  return (bonds->state[i] & FixGPDBonds::FRAGMENT) != 0;
}

void *PairGPDBond::extract(const char *name, int &dim)
{
  dim = 0;
  if (strcmp(name, "h") == 0) return (void *) &h;
  if (strcmp(name, "dt_stable") == 0) return (void *) &dt_stable;
  return nullptr;
}

/* ----------------------------------------------------------------------
   restart: settings, materials and type pairs (bonds live in fix GPD_BONDS)
------------------------------------------------------------------------- */

void PairGPDBond::write_restart_settings(FILE *fp)
{
  const int kt = kernel_type == gpd::KernelType::CubicSpline ? 0 : 1;
  const int pm = plane_mode == gpd::PlaneMode::Strain ? 0 : 1;
  fwrite(&h, sizeof(double), 1, fp);
  fwrite(&kt, sizeof(int), 1, fp);
  fwrite(&pm, sizeof(int), 1, fp);
  fwrite(&thickness, sizeof(double), 1, fp);
  fwrite(&c_hourglass, sizeof(double), 1, fp);
  fwrite(&alpha_viscosity, sizeof(double), 1, fp);
  fwrite(&dt_safety, sizeof(double), 1, fp);
}

void PairGPDBond::read_restart_settings(FILE *fp)
{
  int kt = 0, pm = 0;
  if (comm->me == 0) {
    utils::sfread(FLERR, &h, sizeof(double), 1, fp, nullptr, error);
    utils::sfread(FLERR, &kt, sizeof(int), 1, fp, nullptr, error);
    utils::sfread(FLERR, &pm, sizeof(int), 1, fp, nullptr, error);
    utils::sfread(FLERR, &thickness, sizeof(double), 1, fp, nullptr, error);
    utils::sfread(FLERR, &c_hourglass, sizeof(double), 1, fp, nullptr, error);
    utils::sfread(FLERR, &alpha_viscosity, sizeof(double), 1, fp, nullptr, error);
    utils::sfread(FLERR, &dt_safety, sizeof(double), 1, fp, nullptr, error);
  }
  MPI_Bcast(&h, 1, MPI_DOUBLE, 0, world);
  MPI_Bcast(&kt, 1, MPI_INT, 0, world);
  MPI_Bcast(&pm, 1, MPI_INT, 0, world);
  MPI_Bcast(&thickness, 1, MPI_DOUBLE, 0, world);
  MPI_Bcast(&c_hourglass, 1, MPI_DOUBLE, 0, world);
  MPI_Bcast(&alpha_viscosity, 1, MPI_DOUBLE, 0, world);
  MPI_Bcast(&dt_safety, 1, MPI_DOUBLE, 0, world);
  kernel_type = kt == 0 ? gpd::KernelType::CubicSpline : gpd::KernelType::WendlandC2;
  plane_mode = pm == 0 ? gpd::PlaneMode::Strain : gpd::PlaneMode::Stress;
}

void PairGPDBond::write_restart(FILE *fp)
{
  write_restart_settings(fp);
  const int nmat = (int) materials.size();
  fwrite(&nmat, sizeof(int), 1, fp);
  for (const auto &m : materials) {
    const int len = (int) m.name.size();
    fwrite(&len, sizeof(int), 1, fp);
    fwrite(m.name.data(), sizeof(char), len, fp);
    const double vals[10] = {m.density, m.youngs, m.poisson, m.sigma_c, m.m_b,
                             m.s,       m.a,      m.sigma_t, m.fracture_energy, 0.0};
    fwrite(vals, sizeof(double), 10, fp);
  }
  const int n = atom->ntypes;
  for (int i = 1; i <= n; i++) fwrite(&material_index[i], sizeof(int), 1, fp);
  for (int i = 1; i <= n; i++)
    for (int j = 1; j <= n; j++) fwrite(&bond_flag[i][j], sizeof(int), 1, fp);
}

void PairGPDBond::read_restart(FILE *fp)
{
  read_restart_settings(fp);
  allocate();
  const int me = comm->me;
  int nmat = 0;
  if (me == 0) utils::sfread(FLERR, &nmat, sizeof(int), 1, fp, nullptr, error);
  MPI_Bcast(&nmat, 1, MPI_INT, 0, world);
  materials.assign(nmat, gpd::Material());
  for (auto &m : materials) {
    int len = 0;
    if (me == 0) utils::sfread(FLERR, &len, sizeof(int), 1, fp, nullptr, error);
    MPI_Bcast(&len, 1, MPI_INT, 0, world);
    m.name.resize(len);
    if (me == 0 && len > 0) utils::sfread(FLERR, &m.name[0], sizeof(char), len, fp, nullptr, error);
    if (len > 0) MPI_Bcast(&m.name[0], len, MPI_CHAR, 0, world);
    double vals[10];
    if (me == 0) utils::sfread(FLERR, vals, sizeof(double), 10, fp, nullptr, error);
    MPI_Bcast(vals, 10, MPI_DOUBLE, 0, world);
    m.density = vals[0];
    m.youngs = vals[1];
    m.poisson = vals[2];
    m.sigma_c = vals[3];
    m.m_b = vals[4];
    m.s = vals[5];
    m.a = vals[6];
    m.sigma_t = vals[7];
    m.fracture_energy = vals[8];
  }
  const int n = atom->ntypes;
  for (int i = 1; i <= n; i++) {
    if (me == 0) utils::sfread(FLERR, &material_index[i], sizeof(int), 1, fp, nullptr, error);
    MPI_Bcast(&material_index[i], 1, MPI_INT, 0, world);
  }
  for (int i = 1; i <= n; i++)
    for (int j = 1; j <= n; j++) {
      if (me == 0) utils::sfread(FLERR, &bond_flag[i][j], sizeof(int), 1, fp, nullptr, error);
      MPI_Bcast(&bond_flag[i][j], 1, MPI_INT, 0, world);
      setflag[i][j] = 1;
    }
}

double PairGPDBond::memory_usage()
{
  double bytes = (double) nmax * (10 + 9 + 1) * sizeof(double);
  bytes += (double) bond_j.capacity() * sizeof(int);
  bytes += (double) (bond_g.capacity() + bond_k.capacity()) * sizeof(double);
  return bytes;
}
