#include "failure.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gpd {

PlaneFailure plane_failure(const HoekBrown &hb, double sigma_t, double lambda, const PlaneTraction &tr)
{
  const double sn = tr.sigma_n / lambda, tau = tr.tau / lambda;
  const double xi_t = sn / sigma_t;
  double xi_s = 0.0;
  if (sn < hb.tensile_limit() && tau > 0.0) xi_s = tau / hb.shear_strength(-sn);
  PlaneFailure out;
  if (xi_t >= 1.0 || (xi_t >= xi_s && xi_t > 0.0)) {
    out.ratio = xi_t;
    out.mode = Onset::Tension;
  } else if (xi_s > 0.0) {
    out.ratio = xi_s;
    out.mode = Onset::Shear;
  }
  return out;
}

namespace {

// the unit normal within `cone` of n (same plane: the sign of c does not matter) nearest to c
Vec3 nearest_in_cone(const Vec3 &n, Vec3 c, double cone)
{
  double cg = n.dot(c);
  if (cg < 0.0) {
    c = -c;
    cg = -cg;
  }
  if (cg >= std::cos(cone)) return c;
  Vec3 u = c - cg * n;
  const double un = u.norm();
  if (un == 0.0) return n;
  return std::cos(cone) * n + std::sin(cone) * (u / un);
}

}    // namespace

PlaneFailure bond_failure(const HoekBrown &hb, double sigma_t, double lambda, const Mat3 &sigma, const Vec3 &n,
                          double cone, int dim)
{
  PlaneFailure best = plane_failure(hb, sigma_t, lambda, plane_traction(sigma, n));
  best.normal = n;
  if (cone <= 0.0) return best;

  // principal directions (in-plane in 2D): e_max most tensile, e_min most compressive
  Vec3 e_max = Vec3::Zero(), e_min = Vec3::Zero();
  double s_max;
  if (dim == 2) {
    const Eigen::Matrix2d s2 = sigma.topLeftCorner<2, 2>();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(s2);
    e_min.head<2>() = es.eigenvectors().col(0);
    e_max.head<2>() = es.eigenvectors().col(1);
    s_max = es.eigenvalues()(1);
  } else {
    Eigen::SelfAdjointEigenSolver<Mat3> es;
    es.computeDirect(sigma);
    e_min = es.eigenvectors().col(0);
    e_max = es.eigenvectors().col(2);
    s_max = es.eigenvalues()(2);
  }
  // In 3D the critical normals lie in the plane of e_min and e_max; when the two larger
  // principal stresses are (nearly) equal that plane is not unique, so the critical planes
  // are also taken in the plane of e_min and the projection of n normal to e_min.
  Vec3 axes[2] = {e_max, e_max};
  int naxes = 1;
  if (dim == 3) {
    Vec3 p = n - n.dot(e_min) * e_min;
    const double pn = p.norm();
    if (pn > 1e-12) {
      axes[naxes++] = p / pn;
    }
  }
  Vec3 cand[6];
  int ncand = 0;
  // critical planes at the present minor principal stress s3' = -s_max / lambda (eq. 22c)
  const double base = hb.m_b * (-s_max / lambda) / hb.sigma_c + hb.s;
  const double k = base > 0.0 ? 1.0 + hb.a * hb.m_b * std::pow(base, hb.a - 1.0) : 0.0;
  const double alpha = std::atan(std::sqrt(k));
  for (int q = 0; q < naxes; ++q) {
    cand[ncand++] = axes[q];
    if (base > 0.0) {
      cand[ncand++] = std::cos(alpha) * e_min + std::sin(alpha) * axes[q];
      cand[ncand++] = std::cos(alpha) * e_min - std::sin(alpha) * axes[q];
    }
  }
  for (int c = 0; c < ncand; ++c) {
    const Vec3 m = nearest_in_cone(n, cand[c], cone);
    PlaneFailure pf = plane_failure(hb, sigma_t, lambda, plane_traction(sigma, m));
    pf.normal = m;
    if (pf.ratio > best.ratio) best = pf;
  }
  return best;
}

GaugeConstants gauge_constants(const HoekBrown &hb, double sigma_t)
{
  GaugeConstants k;
  k.hb = hb;
  k.unbounded = !(hb.s > 0.0);
  k.closed_form = hb.a == 0.5;
  k.inv_sigma_t = 1.0 / sigma_t;
  k.A = hb.s * hb.sigma_c * hb.sigma_c;
  k.inv_2A = 1.0 / (2.0 * k.A);
  k.inv_tip = 1.0 / hb.tensile_limit();
  return k;
}

// any a: the root of q(t) = diff / t - sigma_c (m_b s3 / (t sigma_c) + s)^a, positive
// (outside) for small t and negative for large t, by bisection
double gauge_of_extremes_general(const GaugeConstants &k, double s_max, double s_min)
{
  const HoekBrown &hb = k.hb;
  const double gauge = s_max > 0.0 ? s_max * k.inv_sigma_t : 0.0;
  const double s3 = -s_max, diff = s_max - s_min;
  if (diff <= 0.0 && s3 >= 0.0) return gauge;
  const double sc = hb.sigma_c, m = hb.m_b;
  auto outside = [&](double t) {
    const double base = m * s3 / (t * sc) + hb.s;
    return base <= 0.0 || diff / t > sc * std::pow(base, hb.a);
  };
  double lo = 0.0, hi = 1.0;
  while (outside(hi)) hi *= 2.0;
  for (int it = 0; it < 100 && hi - lo > 1e-15 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (outside(mid))
      lo = mid;
    else
      hi = mid;
  }
  double t = hi;
  if (s3 < 0.0) t = std::max(t, -s3 * k.inv_tip);
  return std::max(gauge, t);
}

double failure_gauge(const HoekBrown &hb, double sigma_t, const Mat3 &sigma, int dim)
{
  return failure_gauge(gauge_constants(hb, sigma_t), sigma, dim);
}

double failure_gauge(const GaugeConstants &k, const Mat3 &sigma, int dim)
{
  if (k.unbounded) return std::numeric_limits<double>::infinity();
  double s_max, s_min;
  if (dim == 2) {
    const double c = 0.5 * (sigma(0, 0) + sigma(1, 1));
    const double r = std::hypot(0.5 * (sigma(0, 0) - sigma(1, 1)), sigma(0, 1));
    s_max = c + r;
    s_min = c - r;
  } else {
    Eigen::SelfAdjointEigenSolver<Mat3> es;
    es.computeDirect(sigma, Eigen::EigenvaluesOnly);
    s_min = es.eigenvalues()(0);
    s_max = es.eigenvalues()(2);
  }
  return gauge_of_extremes(k, s_max, s_min);
}

double failure_gauge_bound(const HoekBrown &hb, double sigma_t, const Mat3 &sigma, int dim)
{
  const Voigt6 v = to_voigt(sigma);
  return failure_gauge_bound(gauge_constants(hb, sigma_t), v.data(), dim);
}

}    // namespace gpd
