#include "hoek_brown.h"

#include <algorithm>
#include <cmath>

namespace gpd {

double HoekBrown::principal_strength(double s3) const
{
  const double base = std::max(0.0, m_b * s3 / sigma_c + s);
  return s3 + sigma_c * std::pow(base, a);
}

// Balmer (1952), eq. 18: for s1'(s3'), the envelope point of the circle (s1', s3') is
//   sn' = s3' + (s1' - s3') / (1 + k),  tau = (s1' - s3') sqrt(k) / (1 + k),
// with k = ds1'/ds3' = 1 + a m_b (m_b s3'/sigma_c + s)^(a-1).
void HoekBrown::envelope_point(double s3, double &sn, double &tau) const
{
  const double base = m_b * s3 / sigma_c + s;
  if (base <= 0.0) {
    sn = -tensile_limit();
    tau = 0.0;
    return;
  }
  const double diff = sigma_c * std::pow(base, a);
  const double k = 1.0 + a * m_b * std::pow(base, a - 1.0);
  sn = s3 + diff / (1.0 + k);
  tau = diff * std::sqrt(k) / (1.0 + k);
}

double HoekBrown::minor_principal_at(double sn) const
{
  const double tip = -tensile_limit();
  if (sn <= tip) return tip;
  if (a == 0.5) {
    // u = sqrt(m s3'/sigma_c + s) solves 4u^3 + 3m u^2 - 4(s + m x)u - m(s + m x) = 0, with
    // x = sn'/sigma_c (eq. 20); it has exactly one positive root for sn' > tip.
    const double m = m_b, x = sn / sigma_c;
    const double A = 0.75 * m, B = -(s + m * x), C = -0.25 * m * (s + m * x);
    // depressed cubic u = y - A/3:  y^3 + p y + q = 0
    const double p = B - A * A / 3.0;
    const double q = 2.0 * A * A * A / 27.0 - A * B / 3.0 + C;
    const double disc = q * q / 4.0 + p * p * p / 27.0;
    double u;
    if (disc >= 0.0) {
      const double r = std::sqrt(disc);
      u = std::cbrt(-q / 2.0 + r) + std::cbrt(-q / 2.0 - r) - A / 3.0;
    } else {    // three real roots: the largest is the positive one
      const double rho = std::sqrt(-p / 3.0);
      const double phi = std::acos(std::clamp(-q / (2.0 * rho * rho * rho), -1.0, 1.0));
      u = 2.0 * rho * std::cos(phi / 3.0) - A / 3.0;
    }
    // one Newton step polishes the root to full precision
    const double f = ((4.0 * u + 3.0 * m) * u - 4.0 * (s + m * x)) * u - m * (s + m * x);
    const double df = (12.0 * u + 6.0 * m) * u - 4.0 * (s + m * x);
    if (df != 0.0) u -= f / df;
    return sigma_c * (u * u - s) / m;
  }
  // general a: sn'(s3') is increasing; bracket and bisect-safeguarded Newton on s3'
  double lo = tip, hi = std::max(sn, 0.0) + sigma_c;
  double snv, tau;
  envelope_point(hi, snv, tau);
  while (snv < sn) {
    hi = 2.0 * hi + sigma_c;
    envelope_point(hi, snv, tau);
  }
  double s3 = 0.5 * (lo + hi);
  for (int it = 0; it < 200; ++it) {
    envelope_point(s3, snv, tau);
    const double g = snv - sn;
    if (g > 0.0)
      hi = s3;
    else
      lo = s3;
    if (std::fabs(g) <= 1e-15 * (std::fabs(sn) + sigma_c) || hi - lo <= 1e-15 * (std::fabs(hi) + sigma_c))
      break;
    // secant-like step from a numerical derivative, kept inside the bracket
    const double ds = 1e-7 * (std::fabs(s3) + sigma_c);
    double sn2, tau2;
    envelope_point(s3 + ds, sn2, tau2);
    const double slope = (sn2 - snv) / ds;
    double next = slope > 0.0 ? s3 - g / slope : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    s3 = next;
  }
  return s3;
}

double HoekBrown::shear_strength(double sn) const
{
  if (sn <= -tensile_limit()) return 0.0;
  double snv, tau;
  envelope_point(minor_principal_at(sn), snv, tau);
  return tau;
}

}    // namespace gpd

namespace gpd {

ParameterProblem check_hoek_brown(const HoekBrown &hb, bool any_a)
{
  if (!(hb.sigma_c > 0.0)) return {"sigma_c", "must be > 0", hb.sigma_c};
  if (!(hb.m_b > 0.0)) return {"m_b", "must be > 0", hb.m_b};
  // s = 0 (the 1997 criterion's very poor rock mass) gives zero tensile and uniaxial
  // compressive strength: every bond that is not confined would break at once
  if (!(hb.s > 0.0 && hb.s <= 1.0))
    return {"s", hb.s == 0.0 ? "must lie in (0, 1]: s = 0 means zero tensile and uniaxial compressive strength, "
                               "so every bond that is not confined breaks at once (intact rock: s = 1)"
                             : "must lie in (0, 1]",
            hb.s};
  if (any_a) {
    if (!(hb.a > 0.0 && hb.a < 1.0)) return {"a", "must lie in (0, 1)", hb.a};
  } else if (!(hb.a >= 0.5 && hb.a <= 0.65)) {
    return {"a", "must lie in [0.5, 0.65]", hb.a};
  }
  return {};
}

}    // namespace gpd
