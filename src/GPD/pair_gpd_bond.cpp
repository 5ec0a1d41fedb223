/* ----------------------------------------------------------------------
   GPD for LAMMPS: General Particle Dynamics for rock fracture (GPL-2.0).
   pair_style gpd/bond: corrected SPH over fixed virtual bonds.
   Equation numbers refer to doc/theory.rst.
------------------------------------------------------------------------- */

#include "pair_gpd_bond.h"

#include "fix_gpd_bonds.h"

#include "bond_loops.h"
#include "corrected_sph.h"
#include "damage_index.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "update.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <dlfcn.h>
#include <fstream>
#include <sstream>
#include <sys/stat.h>

using namespace LAMMPS_NS;

namespace {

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

// What a path that exists but is not a regular file is, for the message.
const char *file_kind(mode_t mode)
{
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

// a material file is a few kB; anything this large is not one
constexpr long long MAX_MATERIAL_FILE_BYTES = 16LL << 20;

}    // namespace

/* ---------------------------------------------------------------------- */

PairGPDBond::PairGPDBond(LAMMPS *lmp) :
    Pair(lmp), bonds(nullptr), col_correction(-1), col_stiffness(-1), stale_mask(0), fragment_mask(0), thin_mask(0),
    dt_stable(0.0), state_ready(false), bonds_made(false), masses_checked(false), restart_h(0.0), nmax(0),
    fragment(nullptr), thin(nullptr), no_hourglass(nullptr), losing(nullptr), measure(nullptr), x0frame(nullptr), cache_stamp(-1), cache_nlocal(-1)
{
  single_enable = 0;
  restartinfo = 1;
  manybody_flag = 1;
  no_virial_fdotr_compute = 1;
  comm_forward = 12;    // F (up to 9 values) + fragment and thin flags + losing flag
}

PairGPDBond::~PairGPDBond()
{
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
  }
  memory->destroy(fragment);
  memory->destroy(thin);
  memory->destroy(no_hourglass);
  memory->destroy(losing);
  memory->destroy(measure);
  memory->destroy(x0frame);
}

PairGPDBond *PairGPDBond::find(LAMMPS *lmp)
{
  return dynamic_cast<PairGPDBond *>(lmp->force->pair_match("^gpd/bond", 0));
}

void PairGPDBond::allocate()
{
  allocated = 1;
  const int n = atom->ntypes;
  memory->create(setflag, n + 1, n + 1, "pair:setflag");
  memory->create(cutsq, n + 1, n + 1, "pair:cutsq");
  for (int i = 0; i <= n; i++)
    for (int j = 0; j <= n; j++) setflag[i][j] = 0;
  bond_flags = gpd::TypePairTable<int>(n, 0);
  material_index.assign(n + 1, -1);
}

/* ----------------------------------------------------------------------
   pair_style gpd/bond h [kernel cubic|wendland] [plane strain|stress] [thickness t]
                        [hourglass c] [viscosity alpha] [safety C] [law svk|neohookean] [simd yes|no]
------------------------------------------------------------------------- */

void PairGPDBond::settings(int narg, char **arg)
{
  // the bonds, their reference vectors and the per-atom corrections belong to the settings
  // they were made with; they cannot be made again from the deformed state
  const FixGPDBonds *store = FixGPDBonds::find(lmp);
  if ((store && store->created()) || bonds_made)
    error->all(FLERR,
               "pair_style gpd/bond: the virtual bonds exist already (made at the first run); a new "
               "pair_style gpd/bond cannot re-make them from the deformed state. To change h or "
               "another setting, start again from the undeformed input (clear); to continue with "
               "the same settings, leave the pair_style line out (or write_restart and "
               "read_restart)");
  if (narg < 1) error->all(FLERR, "Illegal pair_style gpd/bond command: give the smoothing length h");
  gpd::SolidSettings given;
  given.h = utils::numeric(FLERR, arg[0], false, lmp);
  if (!(given.h > 0.0))
    error->all(FLERR, "pair_style gpd/bond: smoothing length h must be > 0 (got {}); bonds reach 2h", arg[0]);
  if (!gpd::magnitude_problem(given.h).empty())
    error->all(FLERR, "pair_style gpd/bond: smoothing length h {}", gpd::magnitude_problem(given.h));
  if (restart_h > 0.0 && given.h != restart_h)
    error->all(FLERR,
               "pair_style gpd/bond: h = {} differs from h = {} of the restart file, with which the "
               "bonds were made; give h = {} or leave the pair_style line out after read_restart",
               arg[0], restart_h, restart_h);
  params = given;

  int iarg = 1;
  while (iarg < narg) {
    const std::string key = arg[iarg];
    if (iarg + 1 >= narg) error->all(FLERR, "pair_style gpd/bond: keyword {} needs a value", key);
    const std::string val = arg[iarg + 1];
    if (key == "kernel") {
      if (!gpd::parse_kernel_type(val, params.kernel))
        error->all(FLERR, "pair_style gpd/bond: unknown kernel '{}'; use cubic or wendland", val);
    } else if (key == "plane") {
      if (val == "strain")
        params.plane = gpd::PlaneMode::Strain;
      else if (val == "stress")
        params.plane = gpd::PlaneMode::Stress;
      else
        error->all(FLERR, "pair_style gpd/bond: plane must be 'strain' or 'stress', not '{}'", val);
    } else if (key == "thickness") {
      params.thickness = utils::numeric(FLERR, val, false, lmp);
      if (!(params.thickness > 0.0)) error->all(FLERR, "pair_style gpd/bond: thickness must be > 0 (got {})", val);
      if (!gpd::magnitude_problem(params.thickness).empty())
        error->all(FLERR, "pair_style gpd/bond: thickness {}", gpd::magnitude_problem(params.thickness));
    } else if (key == "hourglass") {
      params.c_hourglass = utils::numeric(FLERR, val, false, lmp);
      if (!(params.c_hourglass >= 0.0 && params.c_hourglass <= gpd::kMaxMagnitude))
        error->all(FLERR, "pair_style gpd/bond: hourglass coefficient must be >= 0 and finite (got {})", val);
    } else if (key == "viscosity") {
      params.alpha_viscosity = utils::numeric(FLERR, val, false, lmp);
      if (!(params.alpha_viscosity >= 0.0 && params.alpha_viscosity <= gpd::kMaxMagnitude))
        error->all(FLERR, "pair_style gpd/bond: viscosity coefficient must be >= 0 and finite (got {})", val);
    } else if (key == "safety") {
      params.dt_safety = utils::numeric(FLERR, val, false, lmp);
      if (!(params.dt_safety > 0.0 && params.dt_safety <= 1.0))
        error->all(FLERR, "pair_style gpd/bond: safety factor must lie in (0, 1] (got {})", val);
    } else if (key == "simd") {
      if (val == "yes")
        wide_vectors = true;
      else if (val == "no")
        wide_vectors = false;
      else
        error->all(FLERR, "pair_style gpd/bond: simd must be 'yes' or 'no', not '{}'", val);
    } else if (key == "law") {
      if (!gpd::parse_elastic_law(val, params.law))
        error->all(FLERR, "pair_style gpd/bond: unknown elastic law '{}'; use svk or neohookean", val);
    } else {
      error->all(FLERR,
                 "pair_style gpd/bond: unknown keyword '{}'; known: kernel, plane, thickness, "
                 "hourglass, viscosity, safety, law, simd",
                 key);
    }
    iarg += 2;
  }
  if (domain->dimension == 3 && params.plane == gpd::PlaneMode::Stress)
    error->all(FLERR, "pair_style gpd/bond: 'plane stress' applies to dimension 2 only");
  if (domain->dimension == 3 && params.thickness != 1.0)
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
    bond_flags.set(ilo, ihi, jlo, jhi, flag);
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

  // rank 0 finds and reads the file and checks its bytes and units; all ranks parse the same
  // text
  const std::string file = arg[2];
  std::string problem, text, where;
  if (comm->me == 0) problem = read_material_file(file, where, text);
  int len = (int) problem.size();
  MPI_Bcast(&len, 1, MPI_INT, 0, world);
  problem.resize(len);
  MPI_Bcast(&problem[0], len, MPI_CHAR, 0, world);
  if (!problem.empty()) error->all(FLERR, problem);
  len = (int) text.size();
  MPI_Bcast(&len, 1, MPI_INT, 0, world);
  text.resize(len);
  MPI_Bcast(&text[0], len, MPI_CHAR, 0, world);

  std::vector<std::string> lines;
  int bad_line = 0;
  std::vector<gpd::Material> library;
  problem = gpd::split_material_text(text, lines, bad_line);    // checked on rank 0 already
  if (problem.empty()) problem = gpd::parse_material_lines(lines, library, bad_line);
  if (!problem.empty()) error->all(FLERR, "pair_coeff: material file '{}' line {}: {}", file, bad_line, problem);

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
      if (known.empty()) known = "no material (only comments and blank lines)";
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
  // every pair of types with a material is bonded until 'pair_coeff I J none'
  bond_flags = gpd::TypePairTable<int>(ntypes, 0);
  for (int i = 1; i <= ntypes; i++)
    for (int j = 1; j <= ntypes; j++) {
      setflag[i][j] = 1;
      bond_flags(i, j) = (material_index[i] >= 0 && material_index[j] >= 0) ? 1 : 0;
    }
}

/* ----------------------------------------------------------------------
   rank 0: find the material file (as given, $LAMMPS_POTENTIALS, the plugin's potentials/),
   make sure it is a regular file before opening it (a FIFO or /dev/zero would block or
   never end), read it and check its bytes and its UNITS: tag. Returns "" or the message.
------------------------------------------------------------------------- */

std::string PairGPDBond::read_material_file(const std::string &file, std::string &where, std::string &text)
{
  std::vector<std::string> candidates = {file};
  if (const char *env = std::getenv("LAMMPS_POTENTIALS"))
    if (*env) candidates.push_back(platform::path_join(env, platform::path_basename(file)));
  const std::string dir = plugin_directory();
  if (!dir.empty()) candidates.push_back(dir + "/potentials/" + file);

  where.clear();
  struct stat st;
  for (const std::string &c : candidates) {
    if (stat(c.c_str(), &st) != 0) continue;
    if (!S_ISREG(st.st_mode))
      return fmt::format("pair_coeff: material file '{}' is {}; it must be a regular text file: give the "
                         "path of a material file (doc: GPD material file)",
                         c, file_kind(st.st_mode));
    where = c;
    break;
  }
  if (where.empty())
    return fmt::format("pair_coeff: cannot find material file '{}': looked in the current directory, "
                       "$LAMMPS_POTENTIALS and the package's potentials/ directory; give a correct path",
                       file);
  if ((long long) st.st_size > MAX_MATERIAL_FILE_BYTES)
    return fmt::format("pair_coeff: material file '{}' has {} bytes, more than a material file can have "
                       "({} MiB); it must be a regular text file with one line per material",
                       where, (long long) st.st_size, MAX_MATERIAL_FILE_BYTES >> 20);
  std::ifstream in(where, std::ios::binary);
  if (!in.good())
    return fmt::format("pair_coeff: material file '{}' cannot be opened for reading ({}); check its "
                       "permissions",
                       where, utils::getsyserror());
  std::stringstream all;
  all << in.rdbuf();
  text = all.str();

  std::vector<std::string> lines;
  int bad_line = 0;
  const std::string bytes = gpd::split_material_text(text, lines, bad_line);
  if (!bytes.empty()) return fmt::format("pair_coeff: material file '{}' line {}: {}", where, bad_line, bytes);
  const std::string units = lines.empty() ? "" : gpd::material_units_tag(lines[0]);
  if (units.empty())
    return fmt::format("pair_coeff: material file '{}' has no 'UNITS:' tag in its first line; add e.g. "
                       "'# DATE: ... UNITS: si' as line 1",
                       where);
  if (units != update->unit_style)
    return fmt::format("pair_coeff: material file '{}' is written in '{}' units but the input uses "
                       "'units {}'; use a file in {} units or change the units command",
                       where, units, update->unit_style, update->unit_style);
  return "";
}

/* ---------------------------------------------------------------------- */

void PairGPDBond::init_style()
{
  cauchy_wanted = false;    // asked for again by the fixes' init()
  cauchy_ready = false;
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
  if (params.alpha_viscosity > 0.0 && !comm->ghost_velocity)
    error->all(FLERR, "pair_style gpd/bond viscosity needs ghost velocities: add 'comm_modify vel yes'");

  solid = std::make_unique<gpd::SolidModel>(params, domain->dimension, materials, material_index, bond_flags);
  loops2 = gpd::bond_loops<2>(wide_vectors);
  loops3 = gpd::bond_loops<3>(wide_vectors);

  // the bond store: bonds join the type pairs of the model closer than 2h; the pair keeps
  // L_i and g_i there (they migrate with the atoms) and is told when an atom's bonds change.
  // Once this pair has run with bonds, a new store would make them again from the deformed
  // positions: refuse.
  if (bonds_made && !FixGPDBonds::find(lmp))
    error->all(FLERR,
               "pair gpd/bond: the bond store GPD_BONDS was deleted (unfix); bonds cannot be re-made "
               "from the deformed state: remove the 'unfix GPD_BONDS' line (the store is internal), "
               "or start again from the undeformed input (clear)");
  bonds = FixGPDBonds::instance(lmp);
  gpd::TypePairTable<int> bonded(atom->ntypes, 0);
  for (int a = 1; a <= atom->ntypes; a++)
    for (int b = 1; b <= atom->ntypes; b++) bonded(a, b) = solid->bonded(a, b) ? 1 : 0;
  bonds->configure(solid->bond_cutoff(), bonded);
  col_correction = bonds->add_atom_column("correction", 9, 0.0);
  col_stiffness = bonds->add_atom_column("stiffness", 1, 1.0);
  stale_mask = bonds->add_atom_flag("correction_stale", true);
  fragment_mask = bonds->add_atom_flag("fragment", false);
  thin_mask = bonds->add_atom_flag("thin", false);
  bonds->set_stressless_flag(fragment_mask);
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
  return 2.0 * params.h;
}

/* ----------------------------------------------------------------------
   stable time step, eq. (15), reported at every run setup; a timestep above it is warned
   about, one above kTimestepErrorFactor times the limit of stability (C = 1) is refused
------------------------------------------------------------------------- */

void PairGPDBond::setup()
{
  if (bonds && bonds->created()) {
    bonds_made = true;
    if (!masses_checked) check_masses();
    masses_checked = true;
  }

  double vmax_local = 0.0;
  double **v = atom->v;
  for (int i = 0; i < atom->nlocal; i++)
    vmax_local = std::max(vmax_local, v[i][0] * v[i][0] + v[i][1] * v[i][1] + v[i][2] * v[i][2]);
  double vmax = 0.0;
  MPI_Allreduce(&vmax_local, &vmax, 1, MPI_DOUBLE, MPI_MAX, world);
  vmax = std::sqrt(vmax);
  dt_stable = solid->stable_time_step(vmax);
  if (comm->me == 0)
    utils::logmesg(lmp,
                   "pair gpd/bond: h = {:.6g}, kernel {}, law {}, c_p = {:.6g}, |v|max = {:.6g}, stable "
                   "time step {:.6g} (safety {}), timestep {:.6g}; bond loops: {} thread(s), {}\n",
                   params.h, gpd::kernel_name(params.kernel), gpd::elastic_law_name(params.law),
                   solid->max_wave_speed(), vmax, dt_stable, params.dt_safety, update->dt, threads(),
                   domain->dimension == 2 ? loops2.name : loops3.name);
  const double limit = solid->stability_limit();
  const double factor = gpd::SolidModel::kTimestepErrorFactor;
  if (update->dt > factor * limit)
    error->all(FLERR,
               "pair gpd/bond: timestep {:.6g} is {:.3g} times the limit of stability h / (c_p sqrt(1 + "
               "c_hg/4)) = {:.6g} (eq. 15 with safety 1); above {} times that limit the explicit "
               "integration blows up: set 'timestep' to at most the stable time step {:.6g}",
               update->dt, update->dt / limit, limit, factor, dt_stable);
  if (update->dt > dt_stable)
    error->warning(FLERR,
                   "pair gpd/bond: timestep {:.6g} exceeds the stable time step {:.6g}; reduce it ({:.3g} "
                   "times the limit of stability {:.6g}; the run stops with an ERROR above {} times)",
                   update->dt, dt_stable, update->dt / limit, limit, factor);
}

/* ----------------------------------------------------------------------
   first setup with bonds: every bonded particle's mass must match its material and the
   spacing (its nearest bond) within gpd::kMassFactor; a mass for the wrong dimension or
   the default mass of atom_style sphere would otherwise run into a non-finite F
------------------------------------------------------------------------- */

void PairGPDBond::check_masses()
{
  const int dim = domain->dimension;
  const int *type = atom->type;
  const tagint *tag = atom->tag;
  bigint nbad_local = 0;
  tagint first = MAXTAGINT;
  double info[4] = {0.0, 0.0, 0.0, 0.0};    // mass, lattice mass, spacing, type
  for (int i = 0; i < atom->nlocal; i++) {
    if (!solid->has_material(type[i]) || bonds->bonds_of(i) == 0) continue;
    double spacing = 0.0;
    for (int k = 0; k < bonds->bonds_of(i); k++) {
      const double r0 = bonds->reference_length(i, k);
      if (k == 0 || r0 < spacing) spacing = r0;
    }
    const double expected = solid->lattice_mass(type[i], spacing);
    if (gpd::mass_matches_spacing(mass_of(i), expected)) continue;
    ++nbad_local;
    if (tag[i] < first) {
      first = tag[i];
      info[0] = mass_of(i);
      info[1] = expected;
      info[2] = spacing;
      info[3] = type[i];
    }
  }
  bigint nbad = 0;
  MPI_Allreduce(&nbad_local, &nbad, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  if (nbad == 0) return;
  tagint lowest = 0;
  MPI_Allreduce(&first, &lowest, 1, MPI_LMP_TAGINT, MPI_MIN, world);
  int owner_local = first == lowest ? comm->me : comm->nprocs, owner = 0;
  MPI_Allreduce(&owner_local, &owner, 1, MPI_INT, MPI_MIN, world);
  MPI_Bcast(info, 4, MPI_DOUBLE, owner, world);
  const int t = (int) info[3];
  const gpd::Material *m = solid->material_of_type(t);
  const std::string formula =
      dim == 2 ? fmt::format("density {:.6g} x spacing^2 {:.6g}^2 x thickness {:.6g}", m->density, info[2],
                             params.thickness)
               : fmt::format("density {:.6g} x spacing^3 {:.6g}^3", m->density, info[2]);
  error->all(FLERR,
             "pair gpd/bond: atom {} (type {}) has mass {:.6g}, but its material and spacing give {} = "
             "{:.6g} (off by a factor {:.3g}; {} bonded atoms are off by more than a factor {}). The "
             "particle volume is mass / density{}: set the mass to density x the particle's {} "
             "(e.g. 'mass {} {:.6g}', or 'set type {} mass ...' for per-atom masses{})",
             lowest, t, info[0], formula, info[1], info[1] > 0.0 ? info[0] / info[1] : 0.0, nbad,
             gpd::kMassFactor, dim == 2 ? " / thickness" : "", dim == 2 ? "area x thickness" : "volume", t,
             info[1], t, dim == 2 ? "; in 2D it is rho dx^2 t, not rho dx^3" : "");
}

double PairGPDBond::mass_of(int i) const
{
  return atom->rmass_flag ? atom->rmass[i] : atom->mass[atom->type[i]];
}

void PairGPDBond::grow_work_arrays()
{
  if (atom->nmax <= nmax) return;
  nmax = atom->nmax;
  memory->destroy(fragment);
  memory->destroy(thin);
  memory->destroy(no_hourglass);
  memory->destroy(losing);
  memory->destroy(measure);
  memory->destroy(x0frame);
  memory->create(fragment, nmax, "pair:gpd_fragment");
  memory->create(thin, nmax, "pair:gpd_thin");
  memory->create(no_hourglass, nmax, "pair:gpd_no_hourglass");
  memory->create(losing, nmax, "pair:gpd_losing");
  memory->create(measure, nmax, "pair:gpd_measure");
  memory->create(x0frame, nmax, gpd::kReferenceStride, "pair:gpd_x0frame");
  for (int i = 0; i < nmax; i++) x0frame[i][3] = 0.0;    // the loops load four lanes
  cache_stamp = -1;
}

// Threads of the bond loops: LAMMPS's thread count (OMP_NUM_THREADS, or 'package omp N').
// Each particle gathers its own bonds and writes only its own results, and global sums are
// taken in particle order afterwards, so every thread count gives the same bits.
int PairGPDBond::threads() const
{
#if defined(_OPENMP)
  return std::max(1, comm->nthreads);
#else
  return 1;
#endif
}

void PairGPDBond::resize_rows(int nlocal, int D)
{
  const size_t n = (size_t) nlocal * bonds->slots();
  row_w.resize(n);
  row_k.resize(n);
  row_constants.resize((size_t) nlocal * (D == 2 ? gpd::kRowConstants<2> : gpd::kRowConstants<3>));
}

template <> const gpd::BondLoops<2> &PairGPDBond::bond_loops<2>() const
{
  return loops2;
}
template <> const gpd::BondLoops<3> &PairGPDBond::bond_loops<3>() const
{
  return loops3;
}

gpd::ActiveBondRows PairGPDBond::writable_rows()
{
  gpd::ActiveBondRows r;
  r.slots = bonds ? bonds->slots() : 0;
  r.w = row_w.data();
  r.k = row_k.data();
  r.constants = row_constants.data();
  r.x0 = x0frame ? x0frame[0] : nullptr;
  return r;
}

gpd::ActiveBonds PairGPDBond::rows() const
{
  gpd::ActiveBondRows r = const_cast<PairGPDBond *>(this)->writable_rows();
  gpd::ActiveBonds a;
  a.slots = r.slots;
  a.count = bonds ? bonds->table().count : nullptr;           // the store's slots in use
  a.partner = bonds ? bonds->partner_indices() : nullptr;    // the store's slots, < 0: not active
  a.w = r.w;
  a.k = r.k;
  a.k_scale = solid ? solid->thickness_factor() : 1.0;    // the rows keep k_ij / t
  a.constants = r.constants;
  a.x0 = r.x0;
  return a;
}

// Particle i's row over its bond slots with w_ij (g_ij = w_ij X_ij, eq. 3) and k_ij / t (eq. 14)
// of the active bonds and its row constants.
template <int D> void PairGPDBond::build_row(const gpd::BondTable &t, int i)
{
  const int *type = atom->type;
  gpd::build_row<D>(t, i, writable_rows(), [&](int k, int j, double &w, double &kw) {
    const double r0 = t.ref_length(i, k);
    w = gpd::kernel_gradient_weight(solid->kernel(), measure[j], r0);
    kw = solid->hourglass_stiffness_per_thickness(type[i], type[j], measure[i], measure[j], r0);
  });
}

// Kernel measures of local and ghost atoms and the rows of active bonds of every local
// atom: valid until the next reneighbouring (the partners' local indices come from the bond
// store); a particle whose bonds change gets its row again in update_corrections().
template <int D> void PairGPDBond::rebuild_cache()
{
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  const int *type = atom->type;
  const int nthreads = threads();
  (void) nthreads;
  for (int i = 0; i < nall; i++) measure[i] = solid->measure(mass_of(i), type[i]);
  update_reference_frame();
  resize_rows(nlocal, D);
  const gpd::BondTable t = bonds->table();
#if defined(_OPENMP)
#pragma omp parallel for num_threads(nthreads) schedule(static)
#endif
  for (int i = 0; i < nlocal; i++) build_row<D>(t, i);
  cache_nlocal = nlocal;
  cache_stamp = bonds->topology_stamp();
}

// x0frame of every local and ghost atom: its reference position (unwrapped, when the bonds
// were made) moved by the periodic images that x has been moved by, in the box lengths the
// bonds were made in: -image prd0 for local atoms, and the ghosts get their owner's shifted
// as LAMMPS shifts x. Then x0_j - x0_i is X_ij for the image j the bond sees (exactly the
// stored value in a direction that is not periodic).
void PairGPDBond::update_reference_frame()
{
  const double *x0 = atom->nlocal > 0 ? bonds->reference_position(0) : nullptr;    // none on an empty rank
  const double *prd0 = bonds->reference_box();
  const imageint *image = atom->image;
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nlocal; i++) {
    const int shift[3] = {(int) (image[i] & IMGMASK) - IMGMAX, (int) (image[i] >> IMGBITS & IMGMASK) - IMGMAX,
                          (int) (image[i] >> IMG2BITS) - IMGMAX};
    for (int d = 0; d < 3; d++) x0frame[i][d] = shift[d] == 0 ? x0[3 * i + d] : x0[3 * i + d] - shift[d] * prd0[d];
  }
  sending_frame = true;
  comm->forward_comm(this, 3);
  sending_frame = false;
}

// L_i = M_i^-1 and g_i = 1 - D_i^f for particles whose bonds changed (eqs. 4, 10c), with
// their rows of active bonds; the rest keep theirs.
template <int D> void PairGPDBond::update_corrections()
{
  const int nlocal = atom->nlocal;
  const gpd::BondTable t = bonds->table();
  double *lcorr = bonds->atom_column(col_correction);
  double *stiffness = bonds->atom_column(col_stiffness);
  const gpd::ActiveBonds a = rows();
  const int nthreads = threads();
  (void) nthreads;
#if defined(_OPENMP)
#pragma omp parallel for num_threads(nthreads) schedule(dynamic, 64)
#endif
  for (int i = 0; i < nlocal; i++) {
    if (!bonds->flag(i, stale_mask)) continue;
    build_row<D>(t, i);
    double m[D * D];
    gpd::row_shape_matrix<D>(a, i, m);
    const gpd::Mat<D> M = gpd::load_block<D>(m);
    gpd::Mat<D> L;
    const bool material = solid->has_material(atom->type[i]);
    // a free fragment stays one: its bonds only break, and a smaller support that spans the
    // directions again would give it a deformation gradient from partners that moved freely
    // while it had none (a particle of a compressed specimen regaining 17 J at once, a disc
    // particle 81 J; decisions page)
    const bool was_fragment = bonds->flag(i, fragment_mask);
    stiffness[i] = gpd::stiffness_factor(t, i, solid->kernel());
    int intact = 0;
    for (int k = 0; k < a.count[i]; k++) intact += gpd::row_active(a, i, k);
    const bool ok =
        material && !was_fragment && gpd::correction_from_support<D>(intact, stiffness[i] < 1.0, M, L);
    // bonds that span too few directions: a thin particle if damage broke none of them (its
    // support is the body's shape: flaws and surfaces), else a free fragment (theory §2.4)
    const bool thin_i =
        !ok && material && !was_fragment && stiffness[i] == 1.0 && gpd::thin_correction_from_shape<D>(M, L) > 0;
    if (!ok && !thin_i) L.setZero();
    gpd::store_correction<D>(L, lcorr + 9 * (size_t) i);
    bonds->clear_flag(i, stale_mask);
    if (ok || thin_i)
      bonds->clear_flag(i, fragment_mask);
    else
      bonds->set_flag(i, fragment_mask);
    if (thin_i)
      bonds->set_flag(i, thin_mask);
    else
      bonds->clear_flag(i, thin_mask);
  }
}

// Energy released by breaks (theory §3.6, eq. 24d): before the deferred breaks are applied,
// F of every local particle from its bonds as they are (the same rows, so pass 1 reuses F
// for the particles that keep their bonds), and the energy of the particles it changes: those
// losing bonds and those with a bond to one (their hourglass terms see its F). Collective.
template <int D> void PairGPDBond::energy_before_breaks()
{
  using Mat = gpd::Mat<D>;
  const gpd::ActiveBonds a = rows();
  const double *x = atom->x[0];
  const int *type = atom->type;
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  const double *stiffness = bonds->atom_column(col_stiffness);
  const int nthreads = threads();
  (void) nthreads;
  bonds->deferred_break_atoms(break_atoms);
  for (int i = 0; i < nall; i++) losing[i] = 0;
  for (const int i : break_atoms) losing[i] = 1;
#if defined(_OPENMP)
#pragma omp parallel for num_threads(nthreads) schedule(static)
#endif
  for (int i = 0; i < nlocal; i++) deformation_of<D>(a, i);
  send_deformation<D>(true);
  const bool hourglass = params.c_hourglass > 0.0;
  release_set.clear();
  energy_before.clear();
  in_release.assign(nlocal, 0);
  breaks_applied.assign(nlocal, 0);
  for (const int i : break_atoms)
    for (int k = 0; k < bonds->bonds_of(i); k++) breaks_applied[i] += bonds->pending(i, k);
  for (int i = 0; i < nlocal; i++) {
    bool changes = losing[i];
    for (int m = 0; m < a.count[i] && !changes; m++) changes = gpd::row_active(a, i, m) && losing[a.partner[a.row(i) + m]];
    if (!changes) continue;
    double e = 0.0;
    if (!fragment[i]) {    // as pass 2 of compute_dim() evaluates it
      Mat P;
      double w = 0.0;
      solid->piola<D>(load_deformation<D>(i), type[i], stiffness[i], P, w);
      e = solid->thickness_factor() * measure[i] * w;
      if (hourglass && !thin[i]) {
        double Q[D * D], fh[D];
        e += bond_loops<D>().hourglass_energy(a, x, fcolumns.data(), no_hourglass, i, Q, fh);
      }
    }
    release_set.push_back(i);
    energy_before.push_back(e);
    in_release[i] = 1;
  }
}

// Pass 1 for local particle i (eq. 6): its fragment flag, and F_i into its padded columns
// (F = I for a free fragment or a particle without material; fcolumns sized for all atoms).
template <int D> gpd::Mat<D> PairGPDBond::deformation_of(const gpd::ActiveBonds &a, int i)
{
  using Mat = gpd::Mat<D>;
  fragment[i] = !solid->has_material(atom->type[i]) || bonds->flag(i, fragment_mask);
  thin[i] = !fragment[i] && bonds->flag(i, thin_mask);
  no_hourglass[i] = fragment[i] || thin[i];
  if (fragment[i]) {
    store_deformation<D>(i, Mat::Identity());
    return Mat::Identity();
  }
  double G[D * D];
  bond_loops<D>().deformation_sum(a, atom->x[0], i, G);
  const Mat L = gpd::load_correction<D>(bonds->atom_column(col_correction) + 9 * (size_t) i);
  Mat F = gpd::deformation_gradient<D>(gpd::load_block<D>(G), L);
  if (thin[i]) F = solid->complete_thin_gradient<D>(F, L, atom->type[i]);    // eqs. 6b-6c
  store_deformation<D>(i, F);
  return F;
}

// F_i of a local atom into its padded columns (the padding lanes zero: the communication
// writes only the D lanes of each column)
template <int D> void PairGPDBond::store_deformation(int i, const gpd::Mat<D> &F)
{
  double block[D * D];
  gpd::store_block<D>(F, block);
  gpd::to_columns<D>(block, &fcolumns[(size_t) gpd::kColumnBlock<D> * i]);
}

// F_i as the last pass 1 left it (local and ghost atoms)
template <int D> gpd::Mat<D> PairGPDBond::load_deformation(int i) const
{
  return gpd::from_columns<D>(&fcolumns[(size_t) gpd::kColumnBlock<D> * i]);
}

// the padded columns of F of every local and ghost atom, before pass 1 fills the local ones
template <int D> void PairGPDBond::size_deformation()
{
  fcolumns.resize((size_t) gpd::kColumnBlock<D> * (atom->nlocal + atom->nghost));
}

// F and the fragment flags (and the losing flags, before breaks are applied) to the ghosts
template <int D> void PairGPDBond::send_deformation(bool with_losing)
{
  comm_fields.clear();
  for (int c = 0; c < D; c++) comm_fields.add(fcolumns.data() + gpd::kColumnLanes<D> * c, gpd::kColumnBlock<D>, D);
  comm_fields.add(fragment, 1, 1);
  comm_fields.add(thin, 1, 1);
  if (with_losing) comm_fields.add(losing, 1, 1);
  comm->forward_comm(this, comm_fields.width());
  const int nall = atom->nlocal + atom->nghost;
  for (int i = atom->nlocal; i < nall; i++) no_hourglass[i] = fragment[i] || thin[i];
}

/* ---------------------------------------------------------------------- */

void PairGPDBond::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  state_ready = false;
  cauchy_ready = false;
  if (!bonds || !bonds->created()) return;
  if (domain->dimension == 2)
    compute_dim<2>();
  else
    compute_dim<3>();
  state_ready = true;
}

template <int D> void PairGPDBond::compute_dim()
{
  using Vec = gpd::Vec<D>;
  using Mat = gpd::Mat<D>;

  constexpr int B = gpd::kColumnBlock<D>;
  grow_work_arrays();
  size_deformation<D>();
  if (cache_stamp != bonds->topology_stamp() || cache_nlocal != atom->nlocal) rebuild_cache<D>();
  update_corrections<D>();
  // Bonds broken at the end of the last step leave the solid here, at a step's force
  // evaluation and not at a run's set-up (exact continuation); the elastic energy they take
  // out is measured at the same positions first (theory §3.6, eq. 24d).
  const bool releasing = !update->setupflag && bonds->breaks_waiting();
  if (releasing) {
    energy_before_breaks<D>();
    bonds->apply_deferred_breaks();
    update_corrections<D>();
  }

  const gpd::ActiveBonds a = rows();
  const double *x = atom->x[0];
  double **v = atom->v;
  double **f = atom->f;
  const int *type = atom->type;
  const int nlocal = atom->nlocal;
  const double *lcorr = bonds->atom_column(col_correction);
  const double *stiffness = bonds->atom_column(col_stiffness);
  const int nthreads = threads();
  (void) nthreads;
  const bool hourglass = params.c_hourglass > 0.0;    // no hourglass pass without it
  if (eflag_either || releasing) particle_energy.assign(nlocal, 0.0);

  // pass 1: deformation gradient, eq. (6); fragments and non-GPD particles carry F = I.
  // Loud failure (doc/pair_gpd_bond.rst, "Stability checks"): a GPD particle that moved more
  // than kMaxStepFraction h in the last step (|v| dt, velocity Verlet) or moves faster than
  // kMaxSpeedFraction c_p (fragments launched by a failure), a particle with stress
  // whose F is not finite, or an undamaged one (g_i = 1: no bond broken by damage) that is
  // inverted (det F <= 0) stops the run. Damaged particles in crushed zones may invert in
  // legitimate fracture; they are left alone.
  const double speed_limit = std::min(update->dt > 0.0 ? gpd::SolidModel::kMaxStepFraction * params.h / update->dt : HUGE_VAL,
                                      gpd::SolidModel::kMaxSpeedFraction * solid->max_wave_speed());
  const double speed_limit_sq = speed_limit * speed_limit;
  for (int i = 0; i < nlocal; i++) {
    if (!solid->has_material(type[i])) continue;
    const double v2 = v[i][0] * v[i][0] + v[i][1] * v[i][1] + v[i][2] * v[i][2];
    if (!(v2 <= speed_limit_sq)) moved_too_far(i, std::sqrt(v2));
  }
  int first_bad = nlocal;
#if defined(_OPENMP)
#pragma omp parallel for num_threads(nthreads) schedule(static) reduction(min : first_bad)
#endif
  for (int i = 0; i < nlocal; i++) {
    // a particle that keeps its bonds has F from before the breaks, from the same bonds
    const Mat F = releasing && !losing[i] ? load_deformation<D>(i) : deformation_of<D>(a, i);
    if (fragment[i]) continue;
    const double J = F.determinant();
    if (!F.allFinite() || !(J < HUGE_VAL) || (!(J > 0.0) && stiffness[i] == 1.0)) first_bad = std::min(first_bad, i);
  }
  if (first_bad < nlocal) {
    const Mat F = load_deformation<D>(first_bad);
    const double J = F.determinant();
    inverted_particle(first_bad, J, F.allFinite() && J < HUGE_VAL);
  }
  send_deformation<D>(false);
  const int nall = nlocal + atom->nghost;
  const gpd::BondLoops<D> &loops = bond_loops<D>();

  // pass 2: stress P (eq. 9) and hourglass stress (eq. 13) -> A = (P + P_hg) L; the direct
  // hourglass bond force k e (eq. 12) is applied here, where e is known
  const bool energy = eflag_either;
  // the virial summed in passes 2 and 3 (theory §2.8); with viscosity per bond afterwards
  const bool viscous = solid->viscous();
  const bool virial_in_passes = vflag_either && !viscous;
  if (virial_in_passes) particle_virial.assign((size_t) 6 * nlocal, 0.0);
  // the Cauchy stresses a fix asked for, from the same evaluation of the law (GPDSolidState::sigma)
  if (cauchy_wanted) cauchy_local.resize((size_t) 6 * nlocal);
  double *cauchy = cauchy_wanted ? cauchy_local.data() : nullptr;
  // A_i straight into its padded columns (the padding lanes stay zero: written so here, and
  // never by the communication below)
  acolumns.resize((size_t) B * nall);
  double *acol = acolumns.data();
#if defined(_OPENMP)
#pragma omp parallel for num_threads(nthreads) schedule(static)
#endif
  for (int i = 0; i < nlocal; i++) {
    if (fragment[i]) {
      const double zero[D * D] = {};
      gpd::to_columns<D>(zero, acol + (size_t) B * i);
      if (cauchy)
        for (int c = 0; c < 6; c++) cauchy[6 * (size_t) i + c] = 0.0;
      continue;
    }
    const Mat Fi = load_deformation<D>(i);
    Mat P;
    double w = 0.0;
    if (cauchy) {
      solid->piola_cauchy<D>(Fi, type[i], stiffness[i], P, w, cauchy + 6 * (size_t) i);
    } else {
      solid->piola<D>(Fi, type[i], stiffness[i], P, w);
    }
    const double Vi = solid->thickness_factor() * measure[i];
    double e_hg = 0.0;
    const bool energy_i = energy || (releasing && in_release[i]);
    if (hourglass && !thin[i]) {
      double Q[D * D], fh[D];
      if (virial_in_passes) {
        double W[D * D];
        e_hg = loops.hourglass_virial(a, x, fcolumns.data(), no_hourglass, i, Q, fh, W);
        add_virial<D>(W, &particle_virial[(size_t) 6 * i]);
      } else {
        e_hg = energy_i ? loops.hourglass_energy(a, x, fcolumns.data(), no_hourglass, i, Q, fh)
                        : loops.hourglass(a, x, fcolumns.data(), no_hourglass, i, Q, fh);
      }
      for (int d = 0; d < D; d++) f[i][d] += fh[d];
      P -= gpd::load_block<D>(Q) / (2.0 * Vi);
    }
    double A[D * D];
    gpd::store_block<D>(P * gpd::load_correction<D>(lcorr + 9 * (size_t) i), A);
    gpd::to_columns<D>(A, acol + (size_t) B * i);
    if (energy_i) particle_energy[i] = Vi * w + e_hg;
  }
  cauchy_ready = cauchy != nullptr;
  comm_fields.clear();
  for (int c = 0; c < D; c++) comm_fields.add(acol + gpd::kColumnLanes<D> * c, B, D);
  comm->forward_comm(this, comm_fields.width());

  // pass 3: pairwise antisymmetric bond forces, eq. (11), viscosity (eq. 16)
#if defined(_OPENMP)
#pragma omp parallel for num_threads(nthreads) schedule(static)
#endif
  for (int i = 0; i < nlocal; i++) {
    if (!solid->has_material(type[i])) continue;
    const double Vi = solid->thickness_factor() * measure[i];
    double fi[D];
    if (virial_in_passes) {
      double W[D * D];
      loops.stress_force_virial(a, acolumns.data(), i, Vi, fi, x, W);
      add_virial<D>(W, &particle_virial[(size_t) 6 * i]);
    } else {
      loops.stress_force(a, acolumns.data(), i, Vi, fi);
    }
    if (viscous) {
      const size_t r = a.row(i);
      for (int m = 0; m < a.count[i]; m++) {
        const int j = a.partner[r + m];
        if (j < 0) continue;    // not an active bond
        Vec gij;
        gpd::row_gradient<D>(a, i, m, gij.data());
        const Vec vij = Eigen::Map<const Vec>(v[j]) - Eigen::Map<const Vec>(v[i]);
        const Vec fv = solid->viscous_force<D>(type[i], type[j], Vi, gij.norm(), gpd::bond_vector<D>(x, i, j), vij);
        for (int d = 0; d < D; d++) fi[d] += fv[d];
      }
    }
    for (int d = 0; d < D; d++) f[i][d] += fi[d];
  }

  // energy and virial: per particle, then summed in particle order (the same on any
  // number of threads)
  if (releasing) {
    double released = 0.0;
    break_release.assign(nlocal, 0.0);
    for (size_t n = 0; n < release_set.size(); n++) {
      const int i = release_set[n];
      const double e = energy_before[n] - particle_energy[i];
      released += e;
      if (breaks_applied[i] > 0) break_release[i] = e / breaks_applied[i];
    }
    release_step = update->ntimestep;
    bonds->add_released_energy(released);
  }
  if (energy) {
    for (int i = 0; i < nlocal; i++) {
      if (eflag_global) eng_vdwl += particle_energy[i];
      if (eflag_atom) eatom[i] += particle_energy[i];
    }
  }
  if (virial_in_passes)
    sum_virial();
  else if (vflag_either)
    tally_virial<D>();
}

// -W / 2 into a particle's virial (Voigt order xx, yy, zz, xy, xz, yz), W = sum_j x_ij (x) f_ij
template <int D> void PairGPDBond::add_virial(const double *W, double *vv)
{
  vv[0] -= 0.5 * W[0];
  vv[1] -= 0.5 * W[D + 1];
  vv[3] -= 0.5 * W[1];
  if constexpr (D == 3) {
    vv[2] -= 0.5 * W[8];
    vv[4] -= 0.5 * W[2];
    vv[5] -= 0.5 * W[5];
  }
}

// the particles' virials into the global and per-atom sums, in particle order
void PairGPDBond::sum_virial()
{
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nlocal; i++)
    for (int c = 0; c < 6; c++) {
      if (vflag_global) virial[c] += particle_virial[(size_t) 6 * i + c];
      if (vflag_atom) vatom[i][c] += particle_virial[(size_t) 6 * i + c];
    }
}

// pair virial sum over bonds of -(x_ij (x) f_ij) / 2 from each end (theory §2.8), f_ij the
// whole force of the bond on i: stress, hourglass (eq. 12) and viscous (eq. 16) parts
template <int D> void PairGPDBond::tally_virial()
{
  using Vec = gpd::Vec<D>;
  const gpd::ActiveBonds a = rows();
  const double *x = atom->x[0];
  double **v = atom->v;
  const int *type = atom->type;
  const int nlocal = atom->nlocal;
  const bool viscous = solid->viscous();
  particle_virial.assign((size_t) 6 * nlocal, 0.0);
  const int nthreads = threads();
  (void) nthreads;
#if defined(_OPENMP)
#pragma omp parallel for num_threads(nthreads) schedule(static)
#endif
  for (int i = 0; i < nlocal; i++) {
    if (!solid->has_material(type[i])) continue;
    const double Vi = solid->thickness_factor() * measure[i];
    double *vv = &particle_virial[(size_t) 6 * i];
    for (int m = 0; m < a.count[i]; m++) {
      if (!gpd::row_active(a, i, m)) continue;
      double xij[D], fij[D];
      gpd::bond_force<D>(a, x, fcolumns.data(), acolumns.data(), no_hourglass, i, m, Vi, xij, fij);
      if (viscous) {
        const int j = a.partner[a.row(i) + m];
        Vec gij;
        gpd::row_gradient<D>(a, i, m, gij.data());
        const Vec vij = Eigen::Map<const Vec>(v[j]) - Eigen::Map<const Vec>(v[i]);
        const Vec fv = solid->viscous_force<D>(type[i], type[j], Vi, gij.norm(), Eigen::Map<const Vec>(xij), vij);
        for (int d = 0; d < D; d++) fij[d] += fv[d];
      }
      double W[D * D];
      for (int p = 0; p < D; p++)
        for (int q = 0; q < D; q++) W[D * p + q] = xij[p] * fij[q];
      add_virial<D>(W, vv);    // 0.5 (x f) has the bits of (0.5 x) f: the factor is exact
    }
  }
  sum_virial();
}

/* ----------------------------------------------------------------------
   loud failure: the run stops where it blew up (error->one: the rank that sees it)
------------------------------------------------------------------------- */

void PairGPDBond::moved_too_far(int i, double speed)
{
  const double cp = solid->max_wave_speed();
  error->one(FLERR,
             "pair gpd/bond: atom {} moved {:.6g} in one step on step {} (|v| = {:.6g}; the limits are {} h "
             "= {:.6g} per step and {} c_p = {:.6g}): the run has blown up; reduce the timestep (the "
             "stable time step at the start of the run was {:.6g}) or the loading rate{}",
             atom->tag[i], speed * update->dt, update->ntimestep, speed, gpd::SolidModel::kMaxStepFraction,
             gpd::SolidModel::kMaxStepFraction * params.h, gpd::SolidModel::kMaxSpeedFraction,
             gpd::SolidModel::kMaxSpeedFraction * cp, dt_stable,
             params.law == gpd::ElasticLaw::StVenantKirchhoff
                 ? "; under large compression use 'law neohookean' ('law svk' collapses beyond ~20-40 % strain)"
                 : "");
}

void PairGPDBond::inverted_particle(int i, double J, bool inverted)
{
  error->one(FLERR,
             "pair gpd/bond: atom {} {} (det F = {:.6g}{}) on step {}: its neighbours have crossed it and "
             "the run has blown up; {}reduce the timestep (the stable time step at the start of the run "
             "was {:.6g}) or the loading rate, and check that no body is driven through another",
             atom->tag[i], inverted ? "is inverted" : "has a non-finite deformation gradient", J,
             inverted ? " <= 0" : "", update->ntimestep,
             params.law == gpd::ElasticLaw::StVenantKirchhoff
                 ? "'law svk' (St Venant-Kirchhoff) softens in compression and collapses beyond ~20-40 % "
                   "strain: for large compression use 'pair_style gpd/bond ... law neohookean'; or "
                 : "",
             dt_stable);
}

/* ---------------------------------------------------------------------- */

int PairGPDBond::pack_forward_comm(int n, int *list, double *buf, int pbc_flag, int *pbc)
{
  if (!sending_frame) return comm_fields.pack(n, list, buf);
  const double *prd0 = bonds->reference_box();
  int m = 0;
  for (int ii = 0; ii < n; ii++) {
    const double *x0 = x0frame[list[ii]];
    for (int d = 0; d < 3; d++) buf[m++] = pbc_flag && pbc[d] ? x0[d] + pbc[d] * prd0[d] : x0[d];
  }
  return m;
}

void PairGPDBond::unpack_forward_comm(int n, int first, double *buf)
{
  if (!sending_frame) {
    comm_fields.unpack(n, first, buf);
    return;
  }
  int m = 0;
  for (int i = first; i < first + n; i++)
    for (int d = 0; d < 3; d++) x0frame[i][d] = buf[m++];
}

/* ---------------------------------------------------------------------- */

GPDSolidState PairGPDBond::state() const
{
  GPDSolidState s;
  s.model = solid.get();
  s.dim = domain->dimension;
  s.F = fcolumns.empty() ? nullptr : fcolumns.data();
  s.fragment = fragment;
  s.thin = thin;
  s.stiffness = bonds ? bonds->atom_column(col_stiffness) : nullptr;
  s.measure = measure;
  s.rows = rows();
  s.correction = bonds ? bonds->atom_column(col_correction) : nullptr;
  s.valid = state_ready;
  s.sigma = state_ready && cauchy_ready && cauchy_local.size() >= (size_t) 6 * atom->nlocal ? cauchy_local.data()
                                                                                           : nullptr;
  return s;
}

void GPDSolidState::deformation_gradient(int i, double F9[9]) const
{
  for (int c = 0; c < 9; c++) F9[c] = 0.0;
  F9[8] = 1.0;
  if (dim == 2) {
    const gpd::Mat<2> m = deformation<2>(i);
    for (int a = 0; a < 2; a++)
      for (int b = 0; b < 2; b++) F9[3 * a + b] = m(a, b);
  } else {
    const gpd::Mat<3> m = deformation<3>(i);
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < 3; b++) F9[3 * a + b] = m(a, b);
  }
}

void GPDSolidState::cauchy_stress(int i, int type, double sigma[6]) const
{
  if (this->sigma) {    // as the pair computed it with its forces (the same bits as below)
    for (int c = 0; c < 6; c++) sigma[c] = this->sigma[6 * (size_t) i + c];
    return;
  }
  for (int c = 0; c < 6; c++) sigma[c] = 0.0;
  if (fragment[i]) return;    // fragment or not a GPD particle
  const gpd::Mat3 s = dim == 2 ? model->cauchy<2>(deformation<2>(i), type, stiffness[i])
                               : model->cauchy<3>(deformation<3>(i), type, stiffness[i]);
  const gpd::Voigt6 vgt = gpd::to_voigt(s);
  for (int k = 0; k < 6; k++) sigma[k] = vgt[k];
}

void *PairGPDBond::extract(const char *name, int &dim)
{
  dim = 0;
  if (strcmp(name, "h") == 0) return (void *) &params.h;
  if (strcmp(name, "dt_stable") == 0) return (void *) &dt_stable;
  return nullptr;
}

/* ----------------------------------------------------------------------
   restart: settings, materials and type pairs (bonds live in fix GPD_BONDS)
------------------------------------------------------------------------- */

void PairGPDBond::write_restart_settings(FILE *fp)
{
  const int kt = params.kernel == gpd::KernelType::CubicSpline ? 0 : 1;
  const int pm = params.plane == gpd::PlaneMode::Strain ? 0 : 1;
  fwrite(&params.h, sizeof(double), 1, fp);
  fwrite(&kt, sizeof(int), 1, fp);
  fwrite(&pm, sizeof(int), 1, fp);
  fwrite(&params.thickness, sizeof(double), 1, fp);
  fwrite(&params.c_hourglass, sizeof(double), 1, fp);
  fwrite(&params.alpha_viscosity, sizeof(double), 1, fp);
  fwrite(&params.dt_safety, sizeof(double), 1, fp);
}

void PairGPDBond::read_restart_settings(FILE *fp)
{
  int kt = 0, pm = 0;
  double *vals[] = {&params.h, &params.thickness, &params.c_hourglass, &params.alpha_viscosity, &params.dt_safety};
  if (comm->me == 0) {
    utils::sfread(FLERR, vals[0], sizeof(double), 1, fp, nullptr, error);
    utils::sfread(FLERR, &kt, sizeof(int), 1, fp, nullptr, error);
    utils::sfread(FLERR, &pm, sizeof(int), 1, fp, nullptr, error);
    for (int k = 1; k < 5; k++) utils::sfread(FLERR, vals[k], sizeof(double), 1, fp, nullptr, error);
  }
  for (double *p : vals) MPI_Bcast(p, 1, MPI_DOUBLE, 0, world);
  restart_h = params.h;
  MPI_Bcast(&kt, 1, MPI_INT, 0, world);
  MPI_Bcast(&pm, 1, MPI_INT, 0, world);
  params.kernel = kt == 0 ? gpd::KernelType::CubicSpline : gpd::KernelType::WendlandC2;
  params.plane = pm == 0 ? gpd::PlaneMode::Strain : gpd::PlaneMode::Stress;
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
    // slot 9 carries the elastic law of the pair (0 svk, 1 neohookean): files written before
    // the law existed have 0.0 there and read as svk
    const double law = params.law == gpd::ElasticLaw::NeoHookean ? 1.0 : 0.0;
    const double vals[10] = {m.density, m.youngs, m.poisson, m.hb.sigma_c, m.hb.m_b,
                             m.hb.s,    m.hb.a,   m.sigma_t, m.fracture_energy, law};
    fwrite(vals, sizeof(double), 10, fp);
  }
  const int n = atom->ntypes;
  for (int i = 1; i <= n; i++) fwrite(&material_index[i], sizeof(int), 1, fp);
  for (int i = 1; i <= n; i++)
    for (int j = 1; j <= n; j++) fwrite(&bond_flags(i, j), sizeof(int), 1, fp);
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
    m.hb.sigma_c = vals[3];
    m.hb.m_b = vals[4];
    m.hb.s = vals[5];
    m.hb.a = vals[6];
    m.sigma_t = vals[7];
    m.fracture_energy = vals[8];
    params.law = vals[9] == 1.0 ? gpd::ElasticLaw::NeoHookean : gpd::ElasticLaw::StVenantKirchhoff;
  }
  const int n = atom->ntypes;
  for (int i = 1; i <= n; i++) {
    if (me == 0) utils::sfread(FLERR, &material_index[i], sizeof(int), 1, fp, nullptr, error);
    MPI_Bcast(&material_index[i], 1, MPI_INT, 0, world);
  }
  for (int i = 1; i <= n; i++)
    for (int j = 1; j <= n; j++) {
      if (me == 0) utils::sfread(FLERR, &bond_flags(i, j), sizeof(int), 1, fp, nullptr, error);
      MPI_Bcast(&bond_flags(i, j), 1, MPI_INT, 0, world);
      setflag[i][j] = 1;
    }
}

double PairGPDBond::memory_usage()
{
  double bytes = (double) nmax * ((1 + gpd::kReferenceStride) * sizeof(double) + 4 * sizeof(int));
  bytes += (double) (row_w.capacity() + row_constants.capacity()) * sizeof(double) +
      (double) row_k.capacity() * sizeof(float);
  bytes += (double) (particle_energy.capacity() + particle_virial.capacity() + energy_before.capacity()) * sizeof(double);
  bytes += (double) (break_atoms.capacity() + release_set.capacity()) * sizeof(int) + (double) in_release.capacity();
  bytes += (double) (fcolumns.capacity() + acolumns.capacity() + cauchy_local.capacity()) * sizeof(double);
  return bytes;
}
