/* ----------------------------------------------------------------------
   GPD for LAMMPS: General Particle Dynamics for rock fracture (GPL-2.0).
   compute ID group gpd/atom attribute ...
------------------------------------------------------------------------- */

#include "compute_gpd_atom.h"

#include "fix_gpd_bonds.h"
#include "pair_gpd_bond.h"

#include "atom.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "update.h"

#include <cstring>

using namespace LAMMPS_NS;

ComputeGPDAtom::ComputeGPDAtom(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), pair(nullptr), nmax(0), vector_buf(nullptr), array_buf(nullptr)
{
  if (narg < 4)
    error->all(FLERR, "compute gpd/atom: give at least one attribute (sxx ... syz, fxx ... fzz, vol, "
                      "nbond, fragment, thin)");
  static const char *sig[6] = {"sxx", "syy", "szz", "sxy", "sxz", "syz"};
  static const char *defg[9] = {"fxx", "fxy", "fxz", "fyx", "fyy", "fyz", "fzx", "fzy", "fzz"};
  for (int iarg = 3; iarg < narg; iarg++) {
    const char *a = arg[iarg];
    bool found = false;
    for (int k = 0; k < 6 && !found; k++)
      if (strcmp(a, sig[k]) == 0) {
        columns.push_back({SIGMA, k});
        found = true;
      }
    for (int k = 0; k < 9 && !found; k++)
      if (strcmp(a, defg[k]) == 0) {
        columns.push_back({DEFGRAD, k});
        found = true;
      }
    if (!found && strcmp(a, "vol") == 0) {
      columns.push_back({VOLUME, 0});
      found = true;
    }
    if (!found && strcmp(a, "nbond") == 0) {
      columns.push_back({NBOND, 0});
      found = true;
    }
    if (!found && strcmp(a, "fragment") == 0) {
      columns.push_back({FRAGMENT, 0});
      found = true;
    }
    if (!found && strcmp(a, "thin") == 0) {
      columns.push_back({THIN, 0});
      found = true;
    }
    if (!found)
      error->all(FLERR,
                 "compute gpd/atom: unknown attribute '{}'; use sxx syy szz sxy sxz syz (Cauchy "
                 "stress), fxx ... fzz (deformation gradient), vol, nbond, fragment or thin",
                 a);
  }
  peratom_flag = 1;
  size_peratom_cols = columns.size() == 1 ? 0 : (int) columns.size();
}

ComputeGPDAtom::~ComputeGPDAtom()
{
  memory->destroy(vector_buf);
  memory->destroy(array_buf);
}

void ComputeGPDAtom::init()
{
  pair = PairGPDBond::find(lmp);
  if (!pair) error->all(FLERR, "compute gpd/atom requires pair_style gpd/bond");
}

void ComputeGPDAtom::compute_peratom()
{
  invoked_peratom = update->ntimestep;
  if (atom->nmax > nmax) {
    nmax = atom->nmax;
    memory->destroy(vector_buf);
    memory->destroy(array_buf);
    if (size_peratom_cols == 0)
      memory->create(vector_buf, nmax, "gpd/atom:vector");
    else
      memory->create(array_buf, nmax, size_peratom_cols, "gpd/atom:array");
    vector_atom = vector_buf;
    array_atom = array_buf;
  }
  // the library interface may call this without init(): look the pair up here too
  if (!pair) pair = PairGPDBond::find(lmp);
  if (!pair) error->all(FLERR, "compute gpd/atom requires pair_style gpd/bond");
  const GPDSolidState solid = pair->state();
  if (!solid.valid)
    error->all(FLERR, "compute gpd/atom: no GPD state yet; it exists after the first 'run' (run 0 is enough)");
  const FixGPDBonds *bonds = FixGPDBonds::find(lmp);
  const int *type = atom->type;

  const int nlocal = atom->nlocal;
  const int *mask = atom->mask;
  const int ncol = (int) columns.size();
  for (int i = 0; i < nlocal; i++) {
    double sigma[6], F[9];
    bool have_sigma = false, have_F = false;
    for (int c = 0; c < ncol; c++) {
      double value = 0.0;
      if (mask[i] & groupbit) {
        switch (columns[c].field) {
          case SIGMA:
            if (!have_sigma) solid.cauchy_stress(i, type[i], sigma);
            have_sigma = true;
            value = sigma[columns[c].index];
            break;
          case DEFGRAD:
            if (!have_F) solid.deformation_gradient(i, F);
            have_F = true;
            value = F[columns[c].index];
            break;
          case VOLUME:
            value = solid.model->volume(atom->rmass_flag ? atom->rmass[i] : atom->mass[type[i]], type[i]);
            break;
          case NBOND:
            // a bond broken at the end of this step is broken (its force leaves at the next one)
            for (int k = 0; k < bonds->bonds_of(i); k++)
              value += bonds->intact(i, k) && !bonds->pending(i, k) ? 1.0 : 0.0;
            break;
          case FRAGMENT:
            value = solid.fragment[i] ? 1.0 : 0.0;
            break;
          case THIN:
            value = solid.thin && solid.thin[i] ? 1.0 : 0.0;
            break;
        }
      }
      if (size_peratom_cols == 0)
        vector_buf[i] = value;
      else
        array_buf[i][c] = value;
    }
  }
}

double ComputeGPDAtom::memory_usage()
{
  return (double) nmax * (size_peratom_cols ? size_peratom_cols : 1) * sizeof(double);
}
