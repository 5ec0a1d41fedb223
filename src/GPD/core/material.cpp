#include "material.h"

#include <cmath>
#include <cstdlib>
#include <sstream>

namespace gpd {

namespace {

bool to_number(const std::string &word, double &value)
{
  if (word.empty()) return false;
  char *end = nullptr;
  value = std::strtod(word.c_str(), &end);
  return end && *end == '\0' && std::isfinite(value);
}

std::string fmt(double v)
{
  std::ostringstream out;
  out << v;
  return out.str();
}

}    // namespace

std::string validate_material(const Material &m)
{
  const std::string who = "material '" + m.name + "': ";
  if (!(m.density > 0.0)) return who + "density must be > 0 (got " + fmt(m.density) + ")";
  if (!(m.youngs > 0.0)) return who + "Young's modulus E must be > 0 (got " + fmt(m.youngs) + ")";
  if (!(m.poisson > -1.0 && m.poisson < 0.5))
    return who + "Poisson's ratio nu must lie in (-1, 0.5) (got " + fmt(m.poisson) + ")";
  const ParameterProblem hb = check_hoek_brown(m.hb);
  if (!hb.ok()) {
    const std::string what = hb.field == "sigma_c" ? "compressive strength sigma_c" : "Hoek-Brown " + hb.field;
    return who + what + " " + hb.range + " (got " + fmt(hb.value) + ")";
  }
  if (m.sigma_t < 0.0) return who + "tensile strength sigma_t must be > 0, or 0 or '-' for s sigma_c / m_b (got " + fmt(m.sigma_t) + ")";
  if (m.fracture_energy < 0.0)
    return who + "fracture energy G_f must be >= 0 (got " + fmt(m.fracture_energy) + ")";
  return "";
}

std::vector<std::string> split_material_line(const std::string &line)
{
  std::vector<std::string> words;
  std::istringstream in(line.substr(0, line.find('#')));
  std::string w;
  while (in >> w) words.push_back(w);
  return words;
}

std::string parse_material_words(const std::vector<std::string> &words, Material &m)
{
  if (words.size() < 8 || words.size() > 10)
    return "a material line needs 8 to 10 fields: name density E nu sigma_c m_b s a "
           "[sigma_t|-] [G_f]; got " + std::to_string(words.size());
  m = Material();
  m.name = words[0];
  const char *field[] = {"density", "E", "nu", "sigma_c", "m_b", "s", "a"};
  double *target[] = {&m.density, &m.youngs, &m.poisson, &m.hb.sigma_c, &m.hb.m_b, &m.hb.s, &m.hb.a};
  for (int k = 0; k < 7; ++k)
    if (!to_number(words[k + 1], *target[k]))
      return "material '" + m.name + "': field " + field[k] + " is not a number: '" + words[k + 1] + "'";
  if (words.size() >= 9 && words[8] != "-" && !to_number(words[8], m.sigma_t))
    return "material '" + m.name + "': field sigma_t is not a number or '-': '" + words[8] + "'";
  if (words.size() == 10 && !to_number(words[9], m.fracture_energy))
    return "material '" + m.name + "': field G_f is not a number: '" + words[9] + "'";
  return validate_material(m);
}

}    // namespace gpd
