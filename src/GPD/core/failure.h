// Failure criterion of a bond (doc/theory.rst §3.3, eqs. 21-22e). A bond stands for the crack
// plane that would separate its two particles, with normal n = x_ij / |x_ij|:
//   t = sigma_b n,  sigma_n = n.t (tension positive),  tau = |t - sigma_n n|       (eq. 21)
// with sigma_b = (sigma_i + sigma_j) / 2. Tension onset when sigma_n >= sigma_t, otherwise
// shear onset when sigma_n < s sigma_c / m_b and tau >= tau_HB(-sigma_n) (eq. 22). The
// strengths of a bond are scaled by its heterogeneity factor lambda (heterogeneity.h).
#ifndef GPD_CORE_FAILURE_H
#define GPD_CORE_FAILURE_H

#include "hoek_brown.h"
#include "types.h"

#include <algorithm>
#include <cmath>
#include <limits>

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

// Failure ratio of a plane (eq. 22a): xi >= 1 exactly when bond_onset reports onset, with the
// mode it reports. xi_t = sigma_n / sigma_t; xi_s = tau / tau_HB(sigma_n) below the tip of
// the envelope (0 beyond it). The ratio drives the softening law (eq. 24b).
struct PlaneFailure {
  double ratio = 0.0;
  Onset mode = Onset::None;    // the mode that governs (Tension or Shear), None if ratio is 0
  Vec3 normal = Vec3::Zero();  // unit normal of the governing plane (bond_failure; the crack face)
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

// The gauge of a stress with major and minor principal stresses s_max >= s_min (tension
// positive): the criterion involves only these two. GaugeConstants holds what does not
// depend on the stress (reciprocals, the closed form's coefficients for a = 1/2), made once
// per strength for the screen of every particle at every step.
struct GaugeConstants {
  HoekBrown hb;
  bool unbounded = false;      // s <= 0: the origin is on the envelope (gauge infinite)
  bool closed_form = false;    // a = 1/2: the envelope's gauge is a root of a quadratic
  double inv_sigma_t = 0.0, A = 0.0, inv_2A = 0.0, inv_tip = 0.0;
};
GaugeConstants gauge_constants(const HoekBrown &hb, double sigma_t);
double gauge_of_extremes_general(const GaugeConstants &k, double s_max, double s_min);

inline double gauge_of_extremes(const GaugeConstants &k, double s_max, double s_min)
{
  if (k.unbounded) return std::numeric_limits<double>::infinity();
  if (!k.closed_form) return gauge_of_extremes_general(k, s_max, s_min);
  const double gauge = s_max > 0.0 ? s_max * k.inv_sigma_t : 0.0;    // tension cut-off
  const double s3 = -s_max, diff = s_max - s_min;                        // compression positive
  if (diff <= 0.0 && s3 >= 0.0) return gauge;                            // inside for every t
  // Hoek-Brown, a = 1/2: diff^2 = s sigma_c^2 t^2 + m_b sigma_c s3 t, the positive root
  const double B = k.hb.m_b * k.hb.sigma_c * s3;
  double t = (-B + std::sqrt(B * B + 4.0 * k.A * diff * diff)) * k.inv_2A;
  // beyond the tip (base <= 0) the state is outside too: the tip scaling bounds the gauge
  if (s3 < 0.0) t = std::max(t, -s3 * k.inv_tip);
  return std::max(gauge, t);
}

// An upper bound of failure_gauge without an eigen solver, from the Voigt components (xx yy
// zz xy xz yz): in 3D the gauge of the extreme principal stresses p +- sqrt(2/3) |dev sigma|
// (p the mean stress), which bound the true ones; the gauge grows with the major and falls
// with the minor principal stress, and the criterion involves only these two. In 2D the
// gauge itself (the in-plane principal stresses need no eigen solver).
inline double failure_gauge_bound(const GaugeConstants &k, const double *v, int dim)
{
  if (dim == 2) {
    const double c = 0.5 * (v[0] + v[1]), h = 0.5 * (v[0] - v[1]);
    const double r = std::sqrt(h * h + v[3] * v[3]);
    return gauge_of_extremes(k, c + r, c - r);
  }
  const double p = (v[0] + v[1] + v[2]) / 3.0;
  const double d0 = v[0] - p, d1 = v[1] - p, d2 = v[2] - p;
  const double dev_sq = d0 * d0 + d1 * d1 + d2 * d2 + 2.0 * (v[3] * v[3] + v[4] * v[4] + v[5] * v[5]);
  const double r = std::sqrt(2.0 / 3.0 * dev_sq);
  return gauge_of_extremes(k, p + r, p - r);
}
double failure_gauge_bound(const HoekBrown &hb, double sigma_t, const Mat3 &sigma, int dim);
double failure_gauge(const GaugeConstants &k, const Mat3 &sigma, int dim);

// The largest of n gauges (or bounds); infinite if one is NaN (a NaN bounds nothing).
inline double largest_gauge(const double *g, int n)
{
  double g_max = 0.0;
  for (int k = 0; k < n; ++k)
    if (!(g[k] <= g_max)) g_max = g[k] > g_max ? g[k] : std::numeric_limits<double>::infinity();
  return g_max;
}

// The gauge test (eq. 22e) of all bonds of a particle at once: b_i bounds its gauge, b_max
// the gauge of each partner, lambda_min is at most each bond's factor. A bond that can fail
// has (g_i + g_j) / 2 >= lambda_ij >= lambda_min; `margin` (just below 1) covers round-off,
// as in the test of a single bond, (g_i + g_j) / 2 < margin lambda_ij. A NaN or infinite
// bound skips nothing.
inline bool bonds_screened(double b_i, double b_max, double lambda_min, double margin)
{
  return 0.5 * (b_i + b_max) < margin * lambda_min;
}

// A crack through an intact bond (theory eq. 22f). The corrected gradient judges a particle by
// its support, so the two sides of a crack can each be at rest while a bond between them
// stretches with the crack and carries nothing. The bond fails in tension once it is longer
// than its reference length, and than the deformation gradient of either side makes it, by
// more than kBridgeMargin times the opening at which it would carry its tensile strength
// elastically, sigma_b |X| / E. The margin is above the error of F next to broken bonds
// (decisions.rst, "Cracks through intact bonds").
constexpr double kBridgeMargin = 3.0;

template <int D>
inline bool crack_through_bond(const Mat<D> &Fi, const Mat<D> &Fj, const Vec<D> &X, const Vec<D> &x, double sigma_b,
                               double youngs)
{
  if (!(youngs > 0.0)) return false;
  const double margin = kBridgeMargin * sigma_b * X.norm() / youngs;
  const double r = x.norm();
  return r - X.norm() > margin && r - std::max((Fi * X).norm(), (Fj * X).norm()) > margin;
}

}    // namespace gpd

#endif
