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
  double sigma_t = 0.0;            // tensile strength, Pa; 0: not given, use s sigma_c / m_b
  double fracture_energy = 0.0;    // G_f, J/m^2; 0: not given

  double shear_modulus() const { return youngs / (2.0 * (1.0 + poisson)); }
  double lame_lambda() const { return youngs * poisson / ((1.0 + poisson) * (1.0 - 2.0 * poisson)); }
  double tensile_strength() const { return sigma_t > 0.0 ? sigma_t : hb.tensile_limit(); }
};

// The magnitude every positive quantity of the package's input must have (material
// values with a unit, h, thickness): [kMinMagnitude, kMaxMagnitude]. It keeps every product
// the model forms (lambda, c_p^2 = (lambda + 2 mu) / rho, kernel normalisations, time step)
// a finite normal double; no material in any LAMMPS unit system is outside it.
constexpr double kMinMagnitude = 1.0e-100;
constexpr double kMaxMagnitude = 1.0e100;

// "" if value lies in [kMinMagnitude, kMaxMagnitude], else the predicate of a message,
// e.g. "must lie between 1e-100 and 1e100 (got 1e-320)".
std::string magnitude_problem(double value);

// Reads a number written in decimal notation: [+-] digits [. digits] [e|E [+-] digits]
// (a leading or trailing '.' is allowed). Hexadecimal floats, inf, nan and trailing
// characters are refused, and so is a number whose value overflows or underflows a
// double. Returns "" on success, else why the word is not a number (e.g. "not a decimal
// number").
std::string parse_decimal(const std::string &word, double &value);

// Returns an empty string when the material is usable, otherwise a message naming the
// offending value and the admissible range (doc/materials.rst, "Admissible values").
std::string validate_material(const Material &m);

// Parses one material line already split into words (comments removed):
//   name density E nu sigma_c m_b s a [sigma_t|-] [G_f]
// Returns an empty string on success, otherwise what is wrong with the line.
std::string parse_material_words(const std::vector<std::string> &words, Material &m);

// Splits a line into whitespace-separated words, dropping everything after '#'.
std::vector<std::string> split_material_line(const std::string &line);

// Splits the raw bytes of a material file into lines: a UTF-8 byte order mark at the start
// is skipped, LF and CR LF end a line. A NUL byte, another control character (other than
// tab, form feed or vertical tab) or a CR that is not followed by LF (old Mac line ends) is
// refused. Returns "" on success, else the problem; bad_line is then its 1-based line.
std::string split_material_text(const std::string &text, std::vector<std::string> &lines, int &bad_line);

// The value of the 'UNITS:' tag of a first line, "" when there is none.
std::string material_units_tag(const std::string &first_line);

// Parses the material lines of a file (lines from split_material_text; the first line is
// the header and may hold only a comment). Each material is validated; a name defined
// twice is refused. Returns "" on success, else the problem with its 1-based line in
// bad_line.
std::string parse_material_lines(const std::vector<std::string> &lines, std::vector<Material> &out, int &bad_line);

}    // namespace gpd

#endif
