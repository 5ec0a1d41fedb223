# GPD compiled into LAMMPS (in-tree package, -D PKG_GPD=on).
#
# Not used by this repository's own CMakeLists.txt.  tools/own_lammps.sh copies it into a
# LAMMPS source tree as cmake/Modules/Packages/GPD.cmake, links that tree's src/GPD to this
# repository's src/GPD (the styles, without the plugin entry point gpdplugin.cpp) and adds
# GPD to LAMMPS's package lists, so LAMMPS's own CMake compiles src/GPD/*.cpp and
# registers the styles; this file adds what LAMMPS does not do by itself: the core
# library sources src/GPD/core/*.cpp (plain C++17 + Eigen3), their include path, Eigen3
# and C++17.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
file(GLOB GPD_CORE_SOURCES CONFIGURE_DEPENDS ${LAMMPS_SOURCE_DIR}/GPD/core/[^.]*.cpp)
if(NOT GPD_CORE_SOURCES)
  message(FATAL_ERROR "PKG_GPD: no sources in ${LAMMPS_SOURCE_DIR}/GPD/core")
endif()
target_sources(lammps PRIVATE ${GPD_CORE_SOURCES})
target_include_directories(lammps PRIVATE ${LAMMPS_SOURCE_DIR}/GPD ${LAMMPS_SOURCE_DIR}/GPD/core)
target_link_libraries(lammps PRIVATE Eigen3::Eigen)
target_compile_features(lammps PRIVATE cxx_std_17)
target_compile_definitions(lammps PRIVATE GPD_IN_TREE=1)
