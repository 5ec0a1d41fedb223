// GPD for LAMMPS (GPL-2.0): build-time check that a plugin loads into this LAMMPS.
// Linked against liblammps and the MPI library like lmp; opens the plugin given on the
// command line as LAMMPS's `plugin load` does (RTLD_NOW | RTLD_GLOBAL) and fails with the
// loader's message (e.g. an undefined symbol) instead of a later "Unrecognized pair style".
#include <cstdio>
#include <dlfcn.h>

int main(int argc, char **argv)
{
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <plugin.so>\n", argv[0]);
    return 2;
  }
  void *handle = dlopen(argv[1], RTLD_NOW | RTLD_GLOBAL);
  if (!handle) {
    std::fprintf(stderr,
                 "GPD: ERROR: %s cannot be loaded into this LAMMPS: %s\n"
                 "GPD: build against the LAMMPS and the MPI that will load it "
                 "(-DLAMMPS_DIR, -DMPI_CXX_COMPILER)\n",
                 argv[1], dlerror());
    return 1;
  }
  if (!dlsym(handle, "lammpsplugin_init")) {
    std::fprintf(stderr, "GPD: ERROR: %s has no lammpsplugin_init\n", argv[1]);
    return 1;
  }
  return 0;
}
