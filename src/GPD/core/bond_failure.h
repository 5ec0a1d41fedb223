// Bond onset of fix gpd/damage (doc/theory.rst §3.3-3.4, eqs. 21-23). A bond stands for the
// crack plane that would separate its two particles, with normal n = x_ij / |x_ij|:
//   t = sigma_b n,  sigma_n = n.t (tension positive),  tau = |t - sigma_n n|       (eq. 21)
// with sigma_b = (sigma_i + sigma_j) / 2. Tension onset when sigma_n >= sigma_t, otherwise
// shear onset when sigma_n < s sigma_c / m_b and tau >= tau_HB(-sigma_n) (eq. 22). Weibull heterogeneity scales both strengths of a
// bond by a factor drawn from (seed, lower tag, higher tag) (eq. 23).
#ifndef GPD_CORE_BOND_FAILURE_H
#define GPD_CORE_BOND_FAILURE_H

#include "hoek_brown.h"
#include "types.h"

#include <cmath>
#include <cstdint>

namespace gpd {

enum class Onset { None, Tension, Shear };

struct PlaneTraction {
  double sigma_n;    // tension positive
  double tau;        // >= 0
};

inline PlaneTraction plane_traction(const Mat3 &sigma, const Vec3 &n)
{
  const Vec3 t = sigma * n;
  const double sn = n.dot(t);
  const Vec3 shear = t - sn * n;
  return {sn, shear.norm()};
}

// Strengths are divided out by the bond's Weibull factor lambda (1 without heterogeneity).
inline Onset bond_onset(const HoekBrown &hb, double sigma_t, double lambda, const PlaneTraction &tr)
{
  const double sn = tr.sigma_n / lambda, tau = tr.tau / lambda;
  if (sn >= sigma_t) return Onset::Tension;
  // beyond the tip of the envelope (sigma_t given above s sigma_c / m_b) only the tension
  // cut-off applies: the envelope has no shear strength to compare with there
  if (sn >= hb.tensile_limit()) return Onset::None;
  if (tau > 0.0 && tau >= hb.shear_strength(-sn)) return Onset::Shear;
  return Onset::None;
}

// Failure ratio of a plane (eq. 22a): xi >= 1 exactly when bond_onset reports onset, with the
// mode it reports. xi_t = sigma_n / sigma_t; xi_s = tau / tau_HB(sigma_n) below the tip of
// the envelope (0 beyond it). The ratio drives the softening law (eq. 24b).
struct PlaneFailure {
  double ratio = 0.0;
  Onset mode = Onset::None;    // the mode that governs (Tension or Shear), None if ratio is 0
};

PlaneFailure plane_failure(const HoekBrown &hb, double sigma_t, double lambda, const PlaneTraction &tr);

// Failure ratio of a bond that stands for the planes whose normals lie within the angle
// `cone` of its direction n (eq. 22b). The candidates are the bond plane itself and the
// critical planes of the stress: the major principal direction (tension) and the two
// Hoek-Brown critical planes, whose normals make atan(sqrt(k)) with the major compressive
// axis, k = d sigma1'/d sigma3' (eq. 22c). A candidate outside the cone is replaced by the
// cone direction nearest to it. cone = 0 gives the strict bond-plane criterion; in 2D
// (dim = 2) only in-plane normals are candidates. With a cone at least as wide as the largest
// angular gap between bond directions, the first bond of a uniform stress fails when the
// principal criterion is met.
PlaneFailure bond_failure(const HoekBrown &hb, double sigma_t, double lambda, const Mat3 &sigma, const Vec3 &n,
                          double cone, int dim);

// Gauge of the elastic domain (eq. 22e): the smallest t > 0 with sigma / t inside the
// principal criterion (Hoek-Brown and the tension cut-off; in-plane principal stresses in
// 2D). The domain is convex and contains 0 (s > 0), so the gauge is convex and positively
// homogeneous: a bond between particles with gauges g_i, g_j can only reach onset with the
// Weibull factor lambda when (g_i + g_j) / 2 >= lambda. Used to skip bonds that cannot fail.
// Infinite when s = 0 (the origin is on the envelope: nothing can be skipped).
double failure_gauge(const HoekBrown &hb, double sigma_t, const Mat3 &sigma, int dim);

// Largest angle between a plane normal and the nearest of the given bond directions (as
// planes: n and -n are the same), the cone a bond needs so that the bonds of a particle stand
// for every plane (eq. 22d). 2D: exact, from the sorted in-plane angles; 3D: over a fixed
// Fibonacci set of 2000 test normals on the half sphere. pi/2 without directions.
double plane_covering_angle(const double *dirs, int ndir, int dim);

// Deterministic uniform number in (0, 1) from a seed and an unordered pair of tags.
inline double pair_uniform(std::uint64_t seed, std::int64_t tag_a, std::int64_t tag_b)
{
  auto mix = [](std::uint64_t z) {
    z += 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  };
  const std::uint64_t lo = (std::uint64_t) (tag_a < tag_b ? tag_a : tag_b);
  const std::uint64_t hi = (std::uint64_t) (tag_a < tag_b ? tag_b : tag_a);
  const std::uint64_t z = mix(mix(mix(seed) ^ lo) ^ (hi * 0x632be59bd9b4e019ULL));
  return ((z >> 11) + 0.5) * (1.0 / 9007199254740992.0);    // 53 bits, never 0 or 1
}

// Weibull factor with modulus m and unit mean: (-ln U)^(1/m) / Gamma(1 + 1/m).
struct WeibullScale {
  double inv_m = 1.0, inv_mean = 1.0;
  explicit WeibullScale(double m = 1.0) : inv_m(1.0 / m), inv_mean(1.0 / std::tgamma(1.0 + 1.0 / m)) {}
  double operator()(double u) const { return std::pow(-std::log(u), inv_m) * inv_mean; }
};

inline double weibull_factor(double m, double u)
{
  return WeibullScale(m)(u);
}

// Does the segment P->Q cross the 2D flaw segment A->B (endpoints included)?
bool segment_crosses_segment_2d(const double P[2], const double Q[2], const double A[2], const double B[2]);

// Does the segment P->Q cross the planar rectangle {C + s U + t V : s, t in [0, 1]}?
bool segment_crosses_rectangle_3d(const double P[3], const double Q[3], const double C[3], const double U[3],
                                  const double V[3]);

}    // namespace gpd

#endif
