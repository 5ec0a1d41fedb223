/* -*- c++ -*- ----------------------------------------------------------
   GPD for LAMMPS: General Particle Dynamics for rock fracture (GPL-2.0).
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(gpd/atom,ComputeGPDAtom);
// clang-format on
#else

#ifndef LMP_COMPUTE_GPD_ATOM_H
#define LMP_COMPUTE_GPD_ATOM_H

#include "compute.h"

#include <vector>

namespace LAMMPS_NS {

// Per-atom state of pair gpd/bond for dump custom and Python (doc/compute_gpd_atom.rst).
class ComputeGPDAtom : public Compute {
 public:
  ComputeGPDAtom(class LAMMPS *, int, char **);
  ~ComputeGPDAtom() override;
  void init() override;
  void compute_peratom() override;
  double memory_usage() override;

 private:
  enum Field { SIGMA, DEFGRAD, VOLUME, NBOND, FRAGMENT, THIN };
  struct Column {
    Field field;
    int index;
  };
  std::vector<Column> columns;
  class PairGPDBond *pair;
  int nmax;
  double *vector_buf;
  double **array_buf;
};

}    // namespace LAMMPS_NS

#endif
#endif
