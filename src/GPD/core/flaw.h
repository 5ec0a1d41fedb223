// Pre-existing flaws (doc/theory.rst §3.4): line segments in 2D, planar parallelograms in 3D,
// in the coordinates of the reference configuration. A bond whose reference segment crosses
// a flaw is created broken (a closed pre-existing crack).
#ifndef GPD_CORE_FLAW_H
#define GPD_CORE_FLAW_H

#include <string>
#include <vector>

namespace gpd {

struct Flaw {
  int dim = 2;
  double p[3] = {0.0, 0.0, 0.0};    // 2D: start point; 3D: corner C
  double u[3] = {0.0, 0.0, 0.0};    // 2D: end - start; 3D: edge vector U
  double v[3] = {0.0, 0.0, 0.0};    // 3D: edge vector V (unused in 2D)
};

// 2D flaw from (x1, y1) to (x2, y2); 3D flaw {c + s u + t v : s, t in [0, 1]}. The message is
// empty when the flaw is usable, otherwise it says what is wrong.
Flaw flaw_segment(double x1, double y1, double x2, double y2);
Flaw flaw_parallelogram(const double c[3], const double u[3], const double v[3]);
std::string validate_flaw(const Flaw &f);

// Does the segment P->Q cross the 2D flaw segment A->B (endpoints included)?
bool segment_crosses_segment_2d(const double P[2], const double Q[2], const double A[2], const double B[2]);

// Does the segment P->Q cross the planar rectangle {C + s U + t V : s, t in [0, 1]}?
bool segment_crosses_rectangle_3d(const double P[3], const double Q[3], const double C[3], const double U[3],
                                  const double V[3]);

// Does the reference segment P->Q of a bond cross the flaw (theory §3.4)? An end point within
// `on_flaw` of the flaw's line (2D) or plane (3D) counts as lying on the side its normal
// points to (flaw_normal), so a particle that lies on a flaw keeps its bonds on that side and
// loses those that cross to the other; a bond parallel to the flaw never crosses it. The
// crossing point must lie on the flaw, its edges included.
bool segment_crosses_flaw(const Flaw &f, const double P[3], const double Q[3], double on_flaw = 0.0);

// The finest distance at which the flaw's position is known near the origin of its
// coordinates, given the magnitudes of its end points (about 8 machine epsilons of the
// largest): a flaw whose end points are so far away that this exceeds the on-flaw tolerance
// cannot place particles on a side reliably.
double flaw_position_uncertainty(const Flaw &f);

// Unit normal of the flaw's plane (2D: of its line, in the plane).
void flaw_normal(const Flaw &f, double N[3]);

// Index of the first flaw the segment P->Q crosses, -1 if none.
int first_crossed_flaw(const std::vector<Flaw> &flaws, const double P[3], const double Q[3], double on_flaw = 0.0);

// The reference segment of a bond that both of its ends test: from the reference position of
// the end with the lower atom ID along the bond vector from that end. x0_i, x0_j: unwrapped
// reference positions of the two ends; X_ij the stored bond vector of i (X_ji = -X_ij exactly).
void bond_reference_segment(bool i_is_lower, const double x0_i[3], const double x0_j[3], const double X_ij[3],
                            double P[3], double Q[3]);

}    // namespace gpd

#endif
