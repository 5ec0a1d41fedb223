# GPD for LAMMPS -- General Particle Dynamics (rock fracture with friction)
# as a LAMMPS plugin (gpdplugin.so).
#
# Targets
#   gpdcore         static library, plain C++17 + Eigen3 (src/GPD/core/*.cpp)
#   gpdplugin       LAMMPS plugin module gpdplugin.so   (src/GPD/*.cpp)
#   gpd_core_tests  GoogleTest suite of the core        (unittest/core/*.cpp)
#
# Options
#   GPD_BUILD_PLUGIN  (ON)  build gpdplugin.so; needs find_package(LAMMPS)
#   GPD_BUILD_TESTS   (ON, OFF under scikit-build) build gpd_core_tests
#   GPD_CHECK_LOAD    (ON)  after the build, check that gpdplugin.so loads into liblammps
#
# LAMMPS is located with find_package(LAMMPS). Give -DLAMMPS_DIR=<dir holding
# LAMMPSConfig.cmake> for a cluster install (LAMMPS built with PKG_PLUGIN and
# BUILD_SHARED_LIBS, installed; tested: 4 Feb 2025 and 22 Jul 2025; with
# -DMPI_CXX_COMPILER=<the mpicxx LAMMPS used>); otherwise the CMake package shipped in
# the `lammps` Python module of the selected Python interpreter (pip wheel
# lammps[mpi]) is used.  The plugin never links liblammps or libmpi: those
# symbols come from the host process (lmp, mpirun lmp, or Python).
cmake_minimum_required(VERSION 3.16)

# single source of the version: python/lammps_gpd/__init__.py
file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/python/lammps_gpd/__init__.py" _gpd_version_line
     REGEX "^__version__ *= *[\"'][^\"']+[\"']")
string(REGEX REPLACE "^__version__ *= *[\"']([0-9]+(\\.[0-9]+)*).*" "\\1" GPD_VERSION "${_gpd_version_line}")
if(NOT GPD_VERSION MATCHES "^[0-9]+(\\.[0-9]+)*$")
  set(GPD_VERSION 0.0.0)
endif()

project(GPD VERSION ${GPD_VERSION} LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  set_property(CACHE CMAKE_BUILD_TYPE PROPERTY STRINGS Debug Release RelWithDebInfo MinSizeRel)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

if(DEFINED SKBUILD)
  set(_gpd_tests_default OFF)
else()
  set(_gpd_tests_default ON)
endif()
option(GPD_BUILD_PLUGIN "Build the LAMMPS plugin gpdplugin.so" ON)
option(GPD_BUILD_TESTS "Build the GoogleTest suite of the GPD core" ${_gpd_tests_default})
option(GPD_NATIVE "Optimise for this machine's CPU (-march=native); faster, not portable" OFF)
if(GPD_NATIVE)
  add_compile_options(-march=native)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# threads in the bond loops of pair gpd/bond (LAMMPS's thread count: OMP_NUM_THREADS or
# 'package omp N'); results are the same for any thread count
option(GPD_OPENMP "Run the bond loops on OpenMP threads" ON)
if(GPD_OPENMP)
  find_package(OpenMP COMPONENTS CXX)
  if(NOT OpenMP_CXX_FOUND)
    message(STATUS "GPD: OpenMP not found; the bond loops run on one thread")
  endif()
endif()

# --------------------------------------------------------------------------
# core library (no LAMMPS)
# --------------------------------------------------------------------------
file(GLOB GPD_CORE_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/GPD/core/*.cpp")
if(NOT GPD_CORE_SOURCES)
  message(FATAL_ERROR "GPD: no sources found in ${CMAKE_CURRENT_SOURCE_DIR}/src/GPD/core/*.cpp")
endif()
add_library(gpdcore STATIC ${GPD_CORE_SOURCES})
target_include_directories(gpdcore PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/src/GPD/core")
target_link_libraries(gpdcore PUBLIC Eigen3::Eigen)
target_compile_definitions(gpdcore PUBLIC GPD_VERSION="${PROJECT_VERSION}")
set_target_properties(gpdcore PROPERTIES POSITION_INDEPENDENT_CODE ON)

# --------------------------------------------------------------------------
# LAMMPS plugin
# --------------------------------------------------------------------------
if(GPD_BUILD_PLUGIN)
  # LAMMPS_DIR (cache or environment) or LAMMPS_ROOT given by the user wins;
  # a LAMMPS_DIR that an earlier configure auto-detected is re-detected.
  if(DEFINED ENV{LAMMPS_DIR} OR LAMMPS_ROOT OR DEFINED ENV{LAMMPS_ROOT}
     OR (LAMMPS_DIR AND NOT LAMMPS_DIR STREQUAL GPD_LAMMPS_AUTO_DIR))
    set(_gpd_lammps_auto OFF)
  else()
    set(_gpd_lammps_auto ON)
  endif()

  if(_gpd_lammps_auto)
    # Use the LAMMPS CMake package of the `lammps` Python module.
    # Prefer the interpreter scikit-build passes, then an active venv.
    if(NOT Python3_EXECUTABLE AND Python_EXECUTABLE)
      set(Python3_EXECUTABLE "${Python_EXECUTABLE}")
    endif()
    if(NOT Python3_EXECUTABLE AND DEFINED ENV{VIRTUAL_ENV} AND EXISTS "$ENV{VIRTUAL_ENV}/bin/python")
      set(Python3_EXECUTABLE "$ENV{VIRTUAL_ENV}/bin/python")
    endif()
    set(Python3_FIND_VIRTUALENV FIRST)
    find_package(Python3 REQUIRED COMPONENTS Interpreter)
    # find_spec only locates the package, it does not run lammps/__init__.py
    execute_process(
      COMMAND "${Python3_EXECUTABLE}" -c
        "import importlib.util as u; s = u.find_spec('lammps'); print(list(s.submodule_search_locations)[0])"
      OUTPUT_VARIABLE _gpd_lammps_pkg
      OUTPUT_STRIP_TRAILING_WHITESPACE
      RESULT_VARIABLE _gpd_rc
      ERROR_QUIET)
    if(NOT _gpd_rc EQUAL 0 OR NOT EXISTS "${_gpd_lammps_pkg}/cmake/LAMMPS/LAMMPSConfig.cmake")
      message(FATAL_ERROR
        "GPD: could not find LAMMPS. Either install the wheel into the Python used here "
        "(${Python3_EXECUTABLE}: pip install 'lammps[mpi]==2025.7.22.4.0') or pass "
        "-DLAMMPS_DIR=<dir with LAMMPSConfig.cmake> (e.g. <prefix>/lib/cmake/LAMMPS).")
    endif()
    message(STATUS "GPD: using the LAMMPS CMake package of the lammps Python module in ${_gpd_lammps_pkg}")
    set(_gpd_lammps_dir "${_gpd_lammps_pkg}/cmake/LAMMPS")
    # The exported targets of the PyPI wheel compute their import prefix one
    # directory too high (<site-packages> instead of <site-packages>/lammps),
    # so include/, liblammps.so.0, lmp and phana are not found.  Present the
    # unmodified config files through a shim prefix in the build tree whose
    # layout matches what they expect: <shim>/lib/cmake/LAMMPS/*.cmake plus
    # symlinks <shim>/{include,liblammps.so.0,lmp,phana} -> the package.
    if(NOT EXISTS "${_gpd_lammps_pkg}/../include/lammps/lammps.h"
       AND EXISTS "${_gpd_lammps_pkg}/include/lammps/lammps.h")
      set(_gpd_shim "${CMAKE_BINARY_DIR}/_gpd_lammps_wheel")
      file(REMOVE_RECURSE "${_gpd_shim}")
      file(MAKE_DIRECTORY "${_gpd_shim}/lib/cmake")
      file(COPY "${_gpd_lammps_pkg}/cmake/LAMMPS" DESTINATION "${_gpd_shim}/lib/cmake")
      foreach(_f include liblammps.so.0 liblammps.so lmp phana)
        if(EXISTS "${_gpd_lammps_pkg}/${_f}")
          file(CREATE_LINK "${_gpd_lammps_pkg}/${_f}" "${_gpd_shim}/${_f}" SYMBOLIC)
        endif()
      endforeach()
      set(_gpd_lammps_dir "${_gpd_shim}/lib/cmake/LAMMPS")
    endif()
    set(LAMMPS_DIR "${_gpd_lammps_dir}" CACHE PATH "Directory containing LAMMPSConfig.cmake" FORCE)
    set(GPD_LAMMPS_AUTO_DIR "${_gpd_lammps_dir}" CACHE INTERNAL "LAMMPS_DIR auto-detected from Python")
    # The wheel's LAMMPSConfig does find_dependency(MPI CXX): point FindMPI at
    # the relocatable MPICH wrapper from the `mpich` wheel so that mpi.h
    # matches the libmpi the wheel's liblammps uses.
    if(NOT MPI_CXX_COMPILER)
      execute_process(
        COMMAND "${Python3_EXECUTABLE}" -c
          "import sys, os\ntry:\n from importlib import metadata\n fs = [f for f in (metadata.files('mpich') or []) if f.name == 'mpicxx']\nexcept Exception:\n fs = []\nc = [os.path.realpath(str(f.locate())) for f in fs] + [os.path.join(sys.prefix, 'bin', 'mpicxx')]\nprint(next((p for p in c if os.path.isfile(p)), ''))"
        OUTPUT_VARIABLE _gpd_mpicxx
        OUTPUT_STRIP_TRAILING_WHITESPACE
        ERROR_QUIET)
      if(_gpd_mpicxx)
        message(STATUS "GPD: MPI compiler wrapper hint: ${_gpd_mpicxx}")
        set(MPI_CXX_COMPILER "${_gpd_mpicxx}" CACHE FILEPATH "MPI C++ compiler wrapper")
      endif()
    endif()
  endif()

  # LAMMPS itself builds without the obsolete MPI C++ bindings; so must the plugin, or
  # Open MPI's libmpi_cxx symbols (e.g. MPI::Datatype::Free) are left undefined in
  # gpdplugin.so and it fails to load into an lmp that does not link libmpi_cxx.
  set(MPI_CXX_SKIP_MPICXX ON CACHE BOOL "Do not use the MPI C++ bindings (as LAMMPS)")
  find_package(MPI REQUIRED COMPONENTS CXX)
  find_package(LAMMPS REQUIRED)
  message(STATUS "GPD: LAMMPS ${LAMMPS_VERSION} from ${LAMMPS_DIR}")
  include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/GPDCheckMPI.cmake)
  gpd_check_mpi_matches_lammps()

  get_target_property(_gpd_lmp_incs LAMMPS::lammps INTERFACE_INCLUDE_DIRECTORIES)
  get_target_property(_gpd_lmp_defs LAMMPS::lammps INTERFACE_COMPILE_DEFINITIONS)
  set(GPD_LAMMPS_INCLUDE_DIRS "")
  foreach(_d IN LISTS _gpd_lmp_incs)
    list(APPEND GPD_LAMMPS_INCLUDE_DIRS "${_d}")
    if(IS_DIRECTORY "${_d}/lammps")
      list(APPEND GPD_LAMMPS_INCLUDE_DIRS "${_d}/lammps")
    endif()
  endforeach()
  if(NOT _gpd_lmp_defs)
    set(_gpd_lmp_defs "")
  endif()

  file(GLOB GPD_PLUGIN_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/GPD/*.cpp")
  if(NOT GPD_PLUGIN_SOURCES)
    message(FATAL_ERROR "GPD: no sources found in ${CMAKE_CURRENT_SOURCE_DIR}/src/GPD/*.cpp")
  endif()
  add_library(gpdplugin MODULE ${GPD_PLUGIN_SOURCES})
  target_include_directories(gpdplugin PRIVATE
    "${CMAKE_CURRENT_SOURCE_DIR}/src/GPD"
    ${GPD_LAMMPS_INCLUDE_DIRS}
    ${MPI_CXX_INCLUDE_DIRS})
  target_compile_definitions(gpdplugin PRIVATE ${_gpd_lmp_defs} ${MPI_CXX_COMPILE_DEFINITIONS})
  if(MPI_CXX_COMPILE_OPTIONS)
    target_compile_options(gpdplugin PRIVATE ${MPI_CXX_COMPILE_OPTIONS})
  endif()
  # gpdcore is linked in statically; liblammps/libmpi deliberately are NOT
  target_link_libraries(gpdplugin PRIVATE gpdcore Eigen3::Eigen)
  if(GPD_OPENMP AND OpenMP_CXX_FOUND)
    target_link_libraries(gpdplugin PRIVATE OpenMP::OpenMP_CXX)
  endif()
  set_target_properties(gpdplugin PROPERTIES
    PREFIX ""
    SUFFIX ".so"
    OUTPUT_NAME gpdplugin
    LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}")

  # Build-time load test: a failed `plugin load` is not fatal in LAMMPS (the run only
  # stops later at "Unrecognized pair style"), so check right after linking that
  # gpdplugin.so resolves against this liblammps and MPI (dlopen RTLD_NOW).
  option(GPD_CHECK_LOAD "Check after the build that gpdplugin.so loads into this LAMMPS" ON)
  if(GPD_CHECK_LOAD AND NOT CMAKE_CROSSCOMPILING)
    add_executable(gpd_load_check "${CMAKE_CURRENT_SOURCE_DIR}/cmake/gpd_load_check.cpp")
    target_link_libraries(gpd_load_check PRIVATE ${CMAKE_DL_LIBS})
    # liblammps and libmpi as the lmp executable has them (--no-as-needed: nothing in the
    # checker itself uses their symbols); the build tree RPATH finds both
    target_link_options(gpd_load_check PRIVATE "LINKER:--no-as-needed")
    target_link_libraries(gpd_load_check PRIVATE "${GPD_LIBLAMMPS}" ${MPI_CXX_LIBRARIES})
    add_dependencies(gpdplugin gpd_load_check)
    add_custom_command(TARGET gpdplugin POST_BUILD
      COMMAND gpd_load_check "$<TARGET_FILE:gpdplugin>"
      COMMENT "GPD: checking that gpdplugin.so loads into LAMMPS ${LAMMPS_VERSION}"
      VERBATIM)
  endif()

  # potentials/ next to gpdplugin.so (the plugin looks there)
  file(GLOB GPD_POTENTIALS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/potentials/*.gpd")
  foreach(_p IN LISTS GPD_POTENTIALS)
    get_filename_component(_n "${_p}" NAME)
    configure_file("${_p}" "${CMAKE_BINARY_DIR}/potentials/${_n}" COPYONLY)
  endforeach()
  file(MAKE_DIRECTORY "${CMAKE_BINARY_DIR}/potentials")

  if(DEFINED SKBUILD)
    # wheel: into the python package directory lammps_gpd/
    install(TARGETS gpdplugin LIBRARY DESTINATION lammps_gpd)
    install(FILES ${GPD_POTENTIALS} DESTINATION lammps_gpd/potentials)
  else()
    # plain cmake --install: <prefix>/lib/gpd/gpdplugin.so + potentials/;
    # use with LAMMPS_PLUGIN_PATH=<prefix>/lib/gpd or `plugin load`
    include(GNUInstallDirs)
    install(TARGETS gpdplugin LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/gpd)
    install(FILES ${GPD_POTENTIALS} DESTINATION ${CMAKE_INSTALL_LIBDIR}/gpd/potentials)
  endif()
endif()

# --------------------------------------------------------------------------
# core unit tests
# --------------------------------------------------------------------------
if(GPD_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  file(GLOB GPD_CORE_TEST_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/unittest/core/*.cpp")
  if(GPD_CORE_TEST_SOURCES)
    add_executable(gpd_core_tests ${GPD_CORE_TEST_SOURCES})
    target_link_libraries(gpd_core_tests PRIVATE gpdcore GTest::gtest_main)
    target_compile_definitions(gpd_core_tests PRIVATE
      GPD_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
      GPD_POTENTIALS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/potentials")
    gtest_discover_tests(gpd_core_tests
      WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}"
      DISCOVERY_TIMEOUT 60)
  else()
    message(WARNING "GPD: no core tests found in unittest/core/*.cpp")
  endif()
endif()
