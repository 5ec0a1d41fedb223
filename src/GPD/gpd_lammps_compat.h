/* -*- c++ -*- ----------------------------------------------------------
   GPD for LAMMPS (GPL-2.0). Differences between the LAMMPS versions GPD builds against
   (4 Feb 2025 and 22 Jul 2025), kept in one place.
------------------------------------------------------------------------- */

#ifndef GPD_LAMMPS_COMPAT_H
#define GPD_LAMMPS_COMPAT_H

#include "lammpsplugin_abi.h"

#include "force.h"
#include "lammps.h"
#include "modify.h"

#include <cstring>

namespace GPD_compat {

// Plugins and several LAMMPS instances. LAMMPS 4 Feb 2025 keeps one list of loaded plugin
// styles for the whole process, and its register function skips a style that is already
// in that list: a LAMMPS instance created while another one is open (the Python module,
// two lammps() objects) gets none of the plugin's styles. 22 Jul 2025 gives them to every
// instance. After calling the register function, put the creator into this instance's
// style map if it is not there; a no-op where LAMMPS did it.
inline void ensure_registered(LAMMPS_NS::LAMMPS *lmp, const lammpsplugin_t &p)
{
  using namespace LAMMPS_NS;
  if (std::strcmp(p.style, "pair") == 0) {
    auto *map = lmp->force->pair_map;
    if (map && map->find(p.name) == map->end())
      (*map)[p.name] = (Force::PairCreator) p.creator.v1;
  } else if (std::strcmp(p.style, "fix") == 0) {
    auto *map = lmp->modify->fix_map;
    if (map && map->find(p.name) == map->end())
      (*map)[p.name] = (Modify::FixCreator) p.creator.v2;
  } else if (std::strcmp(p.style, "compute") == 0) {
    auto *map = lmp->modify->compute_map;
    if (map && map->find(p.name) == map->end())
      (*map)[p.name] = (Modify::ComputeCreator) p.creator.v2;
  }
}

}    // namespace GPD_compat

#endif
