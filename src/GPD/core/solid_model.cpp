#include "solid_model.h"

#include <algorithm>

namespace gpd {

SolidModel::SolidModel(const SolidSettings &s, int dim, const std::vector<Material> &materials,
                       const std::vector<int> &type_material, const TypePairTable<int> &bonded) :
    s_(s), dim_(dim), kernel_(s.kernel, dim, s.h), materials_(materials), type_material_(type_material),
    bonded_(bonded)
{
  for (const Material &m : materials_) {
    elastic_.push_back(elastic_constants(m, dim, s.plane));
    wave_speed_.push_back(p_wave_speed(m, dim, s.plane));
  }
}

double SolidModel::max_wave_speed() const
{
  double cp = 0.0;
  for (const double c : wave_speed_) cp = std::max(cp, c);
  return cp;
}

double SolidModel::stable_time_step(double vmax) const
{
  // the hourglass springs stiffen the non-affine modes: c_p sqrt(1 + c/4) (eq. 15)
  return s_.dt_safety * s_.h / (max_wave_speed() * std::sqrt(1.0 + 0.25 * s_.c_hourglass) + vmax);
}

double SolidModel::stability_limit() const
{
  return s_.h / (max_wave_speed() * std::sqrt(1.0 + 0.25 * s_.c_hourglass));
}

}    // namespace gpd
