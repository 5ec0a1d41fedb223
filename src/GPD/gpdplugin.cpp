/* ----------------------------------------------------------------------
   GPD for LAMMPS: General Particle Dynamics for rock fracture (GPL-2.0).
   Plugin entry point: registers the package's styles with LAMMPS.
------------------------------------------------------------------------- */

#include "lammpsplugin_abi.h"

#include "comm.h"
#include "gpd_lammps_compat.h"
#include "error.h"
#include "lammps.h"

#include <mpi.h>

#include <cstdio>
#include <cstring>
#include <string>

#include "compute_gpd_atom.h"
#include "fix_gpd_bonds.h"
#include "fix_gpd_damage.h"
#include "fix_gpd_friction.h"
#include "pair_gpd_bond.h"

using namespace LAMMPS_NS;

static Pair *pair_gpd_bond_creator(LAMMPS *lmp)
{
  return new PairGPDBond(lmp);
}

static Fix *fix_gpd_bonds_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new FixGPDBonds(lmp, argc, argv);
}

static Fix *fix_gpd_damage_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new FixGPDDamage(lmp, argc, argv);
}

static Fix *fix_gpd_friction_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new FixGPDFriction(lmp, argc, argv);
}

static Compute *compute_gpd_atom_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new ComputeGPDAtom(lmp, argc, argv);
}

// ---------------------------------------------------------------------------------------
// MPI guard. The plugin takes its MPI functions from the LAMMPS that loads it but was
// compiled against one MPI's mpi.h; MPICH's and Open MPI's handles and constants differ, so
// an MPICH-built plugin inside an Open MPI LAMMPS (or the reverse, or inside a serial
// LAMMPS with MPI STUBS) would crash in its first MPI call. MPI_Get_library_version has
// the same C signature everywhere: compare the running library's family with the one of
// the headers and, on a mismatch, register styles that stop with the reason.

namespace {

#define GPD_STR2(x) #x
#define GPD_STR(x) GPD_STR2(x)

const char *built_mpi_family()
{
#if defined(MPI_STUBS)
  return "LAMMPS MPI STUBS";
#elif defined(OPEN_MPI)
  return "Open MPI";
#elif defined(MPICH_VERSION) || defined(MPICH)
  return "MPICH";
#else
  return nullptr;    // unknown MPI: no check
#endif
}

const char *built_mpi_version()
{
#if defined(MPI_STUBS)
  return "LAMMPS MPI STUBS";
#elif defined(OPEN_MPI)
  return "Open MPI " GPD_STR(OMPI_MAJOR_VERSION) "." GPD_STR(OMPI_MINOR_VERSION) "." GPD_STR(
      OMPI_RELEASE_VERSION);
#elif defined(MPICH_VERSION)
  return "MPICH " MPICH_VERSION;
#else
  return "an unknown MPI";
#endif
}

const char *running_mpi_family(const std::string &lib)
{
  if (lib.find("STUBS") != std::string::npos) return "LAMMPS MPI STUBS";
  if (lib.find("Open MPI") != std::string::npos) return "Open MPI";
  // MPICH ABI: MPICH, Intel MPI, MVAPICH, Cray MPICH
  if (lib.find("MPICH") != std::string::npos || lib.find("Intel(R) MPI") != std::string::npos ||
      lib.find("MVAPICH") != std::string::npos)
    return "MPICH";
  return nullptr;
}

std::string running_mpi_library()
{
  static char buf[8192];    // >= MPI_MAX_LIBRARY_VERSION_STRING of MPICH (8192), Open MPI (256)
  int len = 0;
  buf[0] = '\0';
  MPI_Get_library_version(buf, &len);
  buf[sizeof(buf) - 1] = '\0';
  std::string s(buf);
  const auto eol = s.find_first_of("\r\n,");
  if (eol != std::string::npos) s.resize(eol);
  return s;
}

std::string mpi_refusal;    // non-empty: this plugin refused to run in this LAMMPS

[[noreturn]] void refuse(LAMMPS *lmp)
{
  lmp->error->all(FLERR, mpi_refusal);
}

Pair *refused_pair(LAMMPS *lmp)
{
  refuse(lmp);
}

Fix *refused_fix(LAMMPS *lmp, int, char **)
{
  refuse(lmp);
}

Compute *refused_compute(LAMMPS *lmp, int, char **)
{
  refuse(lmp);
}

// empty if the MPI of this process is the one the plugin was compiled for
std::string check_mpi()
{
  const char *built = built_mpi_family();
  if (!built) return "";
  const std::string lib = running_mpi_library();
  const char *running = running_mpi_family(lib);
  if (!running || std::strcmp(built, running) == 0) return "";
  return std::string("gpdplugin.so refuses to run in this LAMMPS: it was compiled for ") +
      built_mpi_version() + " but this LAMMPS runs with " + (lib.empty() ? running : lib) +
      "; rebuild the plugin against this LAMMPS and its MPI (cmake -DLAMMPS_DIR=<its "
      "lib/cmake/LAMMPS> -DMPI_CXX_COMPILER=<the mpicxx LAMMPS was built with>)";
}

}    // namespace

extern "C" void lammpsplugin_init(void *lmp, void *handle, void *regfunc)
{
  auto reg = (lammpsplugin_regfunc) regfunc;
  mpi_refusal = check_mpi();
  if (!mpi_refusal.empty()) {
    // said once at load, and again by every gpd style used (instead of a crash)
    auto *host = (LAMMPS *) lmp;
    if (host->comm->me == 0) {
      host->error->warning(FLERR, mpi_refusal);
      if (!host->screen) std::fprintf(stderr, "WARNING: %s\n", mpi_refusal.c_str());
    }
  }
  const bool refused = !mpi_refusal.empty();
  auto register_style = [&](const lammpsplugin_t &p) {
    (*reg)(const_cast<lammpsplugin_t *>(&p), lmp);
    GPD_compat::ensure_registered((LAMMPS *) lmp, p);
  };
  // built against headers without version.h: report the running LAMMPS's own version so
  // the loader's version check compares like with like
  const char *version = ((LAMMPS *) lmp)->version;
  lammpsplugin_t plugin;

  plugin.version = version;
  plugin.style = "pair";
  plugin.name = "gpd/bond";
  plugin.info = "GPD virtual-bond corrected SPH elastic solid";
  plugin.author = "GPD for LAMMPS project";
  plugin.creator.v1 = (lammpsplugin_factory1 *) (refused ? &refused_pair : &pair_gpd_bond_creator);
  plugin.handle = handle;
  register_style(plugin);

  plugin.style = "fix";
  plugin.name = "GPD_BONDS";
  plugin.info = "GPD virtual-bond store (internal, created by pair gpd/bond)";
  plugin.creator.v2 = (lammpsplugin_factory2 *) (refused ? &refused_fix : &fix_gpd_bonds_creator);
  register_style(plugin);

  plugin.style = "fix";
  plugin.name = "gpd/damage";
  plugin.info = "GPD Hoek-Brown bond failure";
  plugin.creator.v2 = (lammpsplugin_factory2 *) (refused ? &refused_fix : &fix_gpd_damage_creator);
  register_style(plugin);

  plugin.name = "gpd/friction";
  plugin.info = "GPD contact with static/kinetic friction";
  plugin.creator.v2 = (lammpsplugin_factory2 *) (refused ? &refused_fix : &fix_gpd_friction_creator);
  register_style(plugin);

  plugin.style = "compute";
  plugin.name = "gpd/atom";
  plugin.info = "GPD per-atom stress, deformation gradient and bond state";
  plugin.creator.v2 = (lammpsplugin_factory2 *) (refused ? &refused_compute : &compute_gpd_atom_creator);
  register_style(plugin);
}
