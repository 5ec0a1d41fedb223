#include "strength.h"

#include <cmath>
#include <limits>
#include <sstream>

namespace gpd {

StrengthOverrides::StrengthOverrides()
{
  sigma_c = m_b = s = a = sigma_t = std::numeric_limits<double>::quiet_NaN();
}

namespace {

double pick(double override_value, double material_value)
{
  return std::isnan(override_value) ? material_value : override_value;
}

std::string got(const std::string &range, double value)
{
  std::ostringstream out;
  out << range << " (got " << value << ")";
  return out.str();
}

}    // namespace

StrengthProblem make_strength(const Material &m, const StrengthOverrides &ov, const StrengthOptions &opt, Strength &out)
{
  out = Strength();
  out.hb.sigma_c = pick(ov.sigma_c, m.hb.sigma_c);
  out.hb.m_b = pick(ov.m_b, m.hb.m_b);
  out.hb.s = pick(ov.s, m.hb.s);
  out.hb.a = pick(ov.a, m.hb.a);
  const ParameterProblem p = check_hoek_brown(out.hb, opt.any_a);
  if (!p.ok())
    return {p.field, got(p.range, p.value) + (p.field == "a" && !opt.any_a ? "; add 'force_a yes' to use it anyway" : "")};
  // the magnitude bound of the material file applies to the overrides too (materials.rst)
  if (!magnitude_problem(out.hb.sigma_c).empty()) return {"sigma_c", magnitude_problem(out.hb.sigma_c)};
  if (!magnitude_problem(out.hb.m_b).empty()) return {"m_b", magnitude_problem(out.hb.m_b)};
  if (!std::isnan(ov.sigma_t) && !magnitude_problem(ov.sigma_t).empty())
    return {"sigma_t", magnitude_problem(ov.sigma_t)};
  out.sigma_t = !std::isnan(ov.sigma_t) ? ov.sigma_t : (m.sigma_t > 0.0 ? m.sigma_t : out.hb.tensile_limit());
  if (!(out.sigma_t > 0.0)) return {"tensile strength", "is zero (s = 0): give sigma_t"};
  out.sigma_t_given = out.sigma_t;
  if (out.sigma_t > out.hb.tensile_limit()) {
    out.sigma_t = out.hb.tensile_limit();
    out.capped = true;
  }
  out.fracture_energy = opt.fracture_energy > 0.0 ? opt.fracture_energy : m.fracture_energy;
  if (opt.need_fracture_energy && !(out.fracture_energy > 0.0))
    return {"law softening needs the fracture energy G_f",
            "(material " + m.name + " gives none): add it to the material file or give G_f"};
  out.youngs = m.youngs;
  return {};
}

}    // namespace gpd
