#include "elastic.h"

#include <cmath>

namespace gpd {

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
  double w;
  svk_piola<3>(F, c, P, w, g);
  return P * F.transpose() / F.determinant();
}

template <> Mat3 svk_cauchy<2>(const Mat<2> &F, const ElasticConstants &c, double g)
{
  const Mat<2> E = 0.5 * (F.transpose() * F - Mat<2>::Identity());
  Mat<2> S;
  double w, S33;
  svk_second_piola<2>(E, c, g, S, w, S33);
  double F33 = 1.0;
  if (c.mode == PlaneMode::Stress) {
    // S33 = 0 of the undamaged law; the in-plane law with lambda* already accounts for it
    const double E33 = -c.lambda3d / (c.lambda3d + 2.0 * c.mu) * E.trace();
    F33 = std::sqrt(1.0 + 2.0 * E33);
  }
  const double J = F.determinant() * F33;
  Mat3 sigma = Mat3::Zero();
  sigma.topLeftCorner<2, 2>() = F * S * F.transpose() / J;
  sigma(2, 2) = F33 * S33 * F33 / J;
  return sigma;
}

}    // namespace gpd
