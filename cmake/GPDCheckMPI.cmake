# gpd_check_mpi_matches_lammps(): configure-time check that the MPI found by
# find_package(MPI) is the MPI that liblammps links.
#
# The plugin is compiled against mpi.h of the MPI found here and takes its MPI symbols from
# the process that loads it (lmp or Python with liblammps).  MPICH and Open MPI headers are
# not interchangeable (an MPICH-built plugin crashes in MPI calls inside an Open MPI lmp),
# and a CMakeCache.txt from an earlier configure keeps the MPI it found then.  The check
# compares the shared-library names (SONAMEs, e.g. libmpi.so.12 = MPICH ABI, libmpi.so.40 =
# Open MPI) of the MPI libraries found with those liblammps needs.
#
# Sets GPD_LIBLAMMPS (real path of the liblammps shared library).
function(gpd_check_mpi_matches_lammps)
  set(_lib "")
  get_target_property(_cfgs LAMMPS::lammps IMPORTED_CONFIGURATIONS)
  foreach(_c IN LISTS _cfgs)
    get_target_property(_l LAMMPS::lammps IMPORTED_LOCATION_${_c})
    if(_l AND NOT _lib)
      set(_lib "${_l}")
    endif()
  endforeach()
  if(NOT _lib)
    get_target_property(_lib LAMMPS::lammps IMPORTED_LOCATION)
  endif()
  if(NOT _lib OR NOT EXISTS "${_lib}")
    message(FATAL_ERROR "GPD: cannot locate the liblammps of LAMMPS::lammps (${_lib}); "
      "LAMMPS must be built with -D BUILD_SHARED_LIBS=on and installed")
  endif()
  get_filename_component(_lib "${_lib}" REALPATH)
  set(GPD_LIBLAMMPS "${_lib}" PARENT_SCOPE)

  find_program(GPD_OBJDUMP NAMES objdump "${CMAKE_OBJDUMP}")
  mark_as_advanced(GPD_OBJDUMP)
  if(NOT GPD_OBJDUMP)
    message(STATUS "GPD: no objdump, MPI of liblammps not checked")
    return()
  endif()
  execute_process(COMMAND "${GPD_OBJDUMP}" -p "${_lib}" OUTPUT_VARIABLE _dyn ERROR_QUIET)
  string(REGEX MATCHALL "NEEDED +lib(mpi|mpich)[^\n ]*" _needed "${_dyn}")
  string(REGEX REPLACE "NEEDED +" "" _needed "${_needed}")
  if(NOT _needed)
    message(WARNING "GPD: ${_lib} links no MPI library (a serial LAMMPS with MPI STUBS?). "
      "gpdplugin.so is compiled against ${MPI_CXX_COMPILER}'s mpi.h and will refuse to run "
      "inside a LAMMPS without that MPI.")
    return()
  endif()
  set(_found "")
  foreach(_m IN LISTS MPI_CXX_LIBRARIES)
    if(EXISTS "${_m}" AND NOT IS_DIRECTORY "${_m}")
      execute_process(COMMAND "${GPD_OBJDUMP}" -p "${_m}" OUTPUT_VARIABLE _d ERROR_QUIET)
      string(REGEX MATCH "SONAME +[^\n ]+" _so "${_d}")
      string(REGEX REPLACE "SONAME +" "" _so "${_so}")
      if(_so)
        list(APPEND _found "${_so}")
      else()
        # a linker script such as "INPUT(libmpi.so.12)" (the mpich wheel's libmpi.so)
        file(READ "${_m}" _txt LIMIT 512)
        string(REGEX MATCHALL "lib[A-Za-z0-9_+-]+\\.so[.0-9]*" _in "${_txt}")
        list(APPEND _found ${_in})
      endif()
    endif()
  endforeach()
  set(_match "")
  foreach(_n IN LISTS _needed)
    if(_n IN_LIST _found)
      set(_match "${_n}")
    endif()
  endforeach()
  if(NOT _match)
    message(FATAL_ERROR
      "GPD: the MPI found here is not the MPI that LAMMPS was built with.\n"
      "  liblammps:          ${_lib}\n"
      "  it links:           ${_needed}\n"
      "  MPI found:          ${MPI_CXX_COMPILER} -> ${MPI_CXX_LIBRARIES} (${_found})\n"
      "Configure with the MPI compiler wrapper LAMMPS was built with, in a fresh build "
      "directory (a CMakeCache.txt keeps the MPI of an earlier configure), e.g.\n"
      "  cmake -S . -B build-mine -DLAMMPS_DIR=<prefix>/lib/cmake/LAMMPS "
      "-DMPI_CXX_COMPILER=<that mpicxx>")
  endif()
  message(STATUS "GPD: MPI ${MPI_CXX_COMPILER} (${_match}) is the MPI of ${_lib}")
endfunction()
