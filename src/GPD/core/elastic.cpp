#include "elastic.h"

#include <cmath>
#include <limits>

namespace gpd {

bool parse_elastic_law(const std::string &word, ElasticLaw &law)
{
  if (word == "svk") {
    law = ElasticLaw::StVenantKirchhoff;
    return true;
  }
  if (word == "neohookean") {
    law = ElasticLaw::NeoHookean;
    return true;
  }
  return false;
}

const char *elastic_law_name(ElasticLaw law)
{
  return law == ElasticLaw::NeoHookean ? "neohookean" : "svk";
}

ElasticConstants elastic_constants(const Material &m, int dim, PlaneMode mode)
{
  ElasticConstants c;
  c.mu = m.shear_modulus();
  c.lambda3d = m.lame_lambda();
  c.mode = mode;
  c.lambda = c.lambda3d;
  if (dim == 2 && mode == PlaneMode::Stress) c.lambda = 2.0 * c.lambda3d * c.mu / (c.lambda3d + 2.0 * c.mu);
  return c;
}

double p_wave_speed(const Material &m, int dim, PlaneMode mode)
{
  const ElasticConstants c = elastic_constants(m, dim, mode);
  return std::sqrt((c.lambda + 2.0 * c.mu) / m.density);
}

template <> Mat3 svk_cauchy<3>(const Mat3 &F, const ElasticConstants &c, double g)
{
  Mat3 P;
  double w, sigma[6];
  svk_piola_cauchy<3>(F, c, g, P, w, sigma);
  return from_voigt(Eigen::Map<const Voigt6>(sigma));
}

template <> Mat3 svk_cauchy<2>(const Mat<2> &F, const ElasticConstants &c, double g)
{
  Mat<2> P;
  double w, sigma[6];
  svk_piola_cauchy<2>(F, c, g, P, w, sigma);
  return from_voigt(Eigen::Map<const Voigt6>(sigma));
}

// ---- compressible neo-Hookean (theory eqs. 10d-10f) ----------------------------------

bool neohookean_piola3(const Mat3 &F, double lambda, double mu, double g, Mat3 &P, double &energy_density)
{
  const double J = F.determinant();
  if (!(J > 0.0) || !F.allFinite() || !std::isfinite(J)) {
    P.setConstant(std::numeric_limits<double>::quiet_NaN());
    energy_density = std::numeric_limits<double>::quiet_NaN();
    return false;
  }
  const Mat3 FinvT = F.inverse().transpose();
  const double lnJ = std::log(J);
  const double I1 = F.squaredNorm();
  if (g >= 1.0) {    // eq. 10d
    P = mu * (F - FinvT) + lambda * lnJ * FinvT;
    energy_density = 0.5 * mu * (I1 - 3.0 - 2.0 * lnJ) + 0.5 * lambda * lnJ * lnJ;
    return true;
  }
  // eq. 10e: g W_dev + (g or 1) W_vol, W_vol(J) = W(J^(1/3) I)
  const double J23 = std::exp(2.0 * lnJ / 3.0);
  const double w_dev = 0.5 * mu * (I1 - 3.0 * J23);
  const double w_vol = 0.5 * mu * (3.0 * J23 - 3.0 - 2.0 * lnJ) + 0.5 * lambda * lnJ * lnJ;
  const double gv = J > 1.0 ? g : 1.0;
  P = g * mu * (F - J23 * FinvT) + gv * (mu * (J23 - 1.0) + lambda * lnJ) * FinvT;
  energy_density = g * w_dev + gv * w_vol;
  return true;
}

namespace {

// Out-of-plane stretch F33 = exp(s) of plane stress: the root of r(s) = F33 P33 = 0 (eq. 10f),
//   r(s) = g mu (F33^2 - J^(2/3)) + gv (mu (J^(2/3) - 1) + lambda ln J),  J = J2 F33,
// which increases with s for g > 0 (for g = 1: mu (F33^2 - 1) + lambda ln J). Newton from the
// small-strain value s = -lambda ln J2 / (lambda + 2 mu), kept inside the bracket by bisection.
double plane_stress_stretch(double J2, double lambda, double mu, double g)
{
  const double lnJ2 = std::log(J2);
  double s = -lambda * lnJ2 / (lambda + 2.0 * mu);
  double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
  const double scale = lambda + 2.0 * mu;
  for (int it = 0; it < 200; ++it) {
    const double lnJ = lnJ2 + s, e2s = std::exp(2.0 * s);
    const double gv = lnJ > 0.0 ? g : 1.0;
    double r, dr;
    if (g >= 1.0) {
      r = mu * (e2s - 1.0) + lambda * lnJ;
      dr = 2.0 * mu * e2s + lambda;
    } else {
      const double J23 = std::exp(2.0 * lnJ / 3.0);
      r = g * mu * (e2s - J23) + gv * (mu * (J23 - 1.0) + lambda * lnJ);
      dr = g * mu * (2.0 * e2s - 2.0 * J23 / 3.0) + gv * (2.0 * mu * J23 / 3.0 + lambda);
    }
    if (std::fabs(r) <= 1e-15 * scale) break;
    if (r > 0.0)
      hi = s;
    else
      lo = s;
    double next = (dr > 0.0) ? s - r / dr : s;
    if (!(next > lo && next < hi) || next == s) {
      if (std::isfinite(lo) && std::isfinite(hi))
        next = 0.5 * (lo + hi);
      else
        next = r > 0.0 ? s - 1.0 : s + 1.0;
    }
    if (std::fabs(next - s) <= 1e-15 * (1.0 + std::fabs(s))) {
      s = next;
      break;
    }
    s = next;
  }
  return std::exp(s);
}

// The 3x3 gradient the 2D law acts on: F2 with F33 = 1 (plane strain) or the plane-stress root.
Mat3 embed_neohookean(const Mat<2> &F, const ElasticConstants &c, double g)
{
  Mat3 F3 = Mat3::Identity();
  F3.topLeftCorner<2, 2>() = F;
  if (c.mode == PlaneMode::Stress) {
    const double J2 = F.determinant();
    if (J2 > 0.0 && std::isfinite(J2)) F3(2, 2) = plane_stress_stretch(J2, c.lambda3d, c.mu, g);
  }
  return F3;
}

}    // namespace

template <>
bool neohookean_piola<3>(const Mat3 &F, const ElasticConstants &c, Mat3 &P, double &energy_density, double g,
                         double *F33)
{
  if (F33) *F33 = 1.0;
  return neohookean_piola3(F, c.lambda3d, c.mu, g, P, energy_density);
}

template <>
bool neohookean_piola<2>(const Mat<2> &F, const ElasticConstants &c, Mat<2> &P, double &energy_density, double g,
                         double *F33)
{
  const Mat3 F3 = embed_neohookean(F, c, g);
  if (F33) *F33 = F3(2, 2);
  Mat3 P3;
  const bool ok = neohookean_piola3(F3, c.lambda3d, c.mu, g, P3, energy_density);
  P = P3.topLeftCorner<2, 2>();
  return ok;
}

template <>
bool neohookean_piola_cauchy<3>(const Mat3 &F, const ElasticConstants &c, double g, Mat3 &P, double &energy_density,
                                double sigma[6])
{
  const bool ok = neohookean_piola3(F, c.lambda3d, c.mu, g, P, energy_density);
  Eigen::Map<Voigt6> out(sigma);
  out = to_voigt(P * F.transpose() / F.determinant());
  return ok;
}

template <>
bool neohookean_piola_cauchy<2>(const Mat<2> &F, const ElasticConstants &c, double g, Mat<2> &P,
                                double &energy_density, double sigma[6])
{
  const Mat3 F3 = embed_neohookean(F, c, g);
  Mat3 P3;
  const bool ok = neohookean_piola3(F3, c.lambda3d, c.mu, g, P3, energy_density);
  P = P3.topLeftCorner<2, 2>();
  Mat3 s = P3 * F3.transpose() / F3.determinant();
  if (c.mode == PlaneMode::Stress) s(2, 2) = 0.0;    // P33 = 0 up to the root tolerance
  Eigen::Map<Voigt6> out(sigma);
  out = to_voigt(s);
  return ok;
}

template <> Mat3 neohookean_cauchy<3>(const Mat3 &F, const ElasticConstants &c, double g)
{
  Mat3 P;
  double w, sigma[6];
  neohookean_piola_cauchy<3>(F, c, g, P, w, sigma);
  return from_voigt(Eigen::Map<const Voigt6>(sigma));
}

template <> Mat3 neohookean_cauchy<2>(const Mat<2> &F, const ElasticConstants &c, double g)
{
  Mat<2> P;
  double w, sigma[6];
  neohookean_piola_cauchy<2>(F, c, g, P, w, sigma);
  return from_voigt(Eigen::Map<const Voigt6>(sigma));
}

}    // namespace gpd
