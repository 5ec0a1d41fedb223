// Angle of the cone of planes a bond stands for (doc/theory.rst §3.3, eq. 22d).
#ifndef GPD_CORE_COVERING_CONE_H
#define GPD_CORE_COVERING_CONE_H

namespace gpd {

// Largest angle between a plane normal and the nearest of the given bond directions (as
// planes: n and -n are the same), the cone a bond needs so that the bonds of a particle stand
// for every plane (eq. 22d). 2D: exact, from the sorted in-plane angles; 3D: over a fixed
// Fibonacci set of 2000 test normals on the half sphere. pi/2 without directions.
double plane_covering_angle(const double *dirs, int ndir, int dim);

}    // namespace gpd

#endif
