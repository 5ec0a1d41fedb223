// Rock material: elastic constants and Hoek-Brown strength parameters, as read from a
// material file (doc/materials.rst). Validation messages say what to change.
#ifndef GPD_CORE_MATERIAL_H
#define GPD_CORE_MATERIAL_H

#include "hoek_brown.h"

#include <string>
#include <vector>

namespace gpd {

struct Material {
  std::string name;
  double density = 0.0;            // kg/m^3
  double youngs = 0.0;             // E, Pa
  double poisson = 0.0;            // nu
  HoekBrown hb;                    // sigma_c (Pa), m_b, s, a
  double sigma_t = 0.0;            // tensile strength, Pa; <= 0: use s sigma_c / m_b
  double fracture_energy = 0.0;    // G_f, J/m^2; <= 0: not given

  double shear_modulus() const { return youngs / (2.0 * (1.0 + poisson)); }
  double lame_lambda() const { return youngs * poisson / ((1.0 + poisson) * (1.0 - 2.0 * poisson)); }
  double tensile_strength() const { return sigma_t > 0.0 ? sigma_t : hb.tensile_limit(); }
};

// Returns an empty string when the material is usable, otherwise a message naming the
// offending value and the admissible range.
std::string validate_material(const Material &m);

// Parses one material line already split into words (comments removed):
//   name density E nu sigma_c m_b s a [sigma_t|-] [G_f]
// Returns an empty string on success, otherwise what is wrong with the line.
std::string parse_material_words(const std::vector<std::string> &words, Material &m);

// Splits a line into whitespace-separated words, dropping everything after '#'.
std::vector<std::string> split_material_line(const std::string &line);

}    // namespace gpd

#endif
