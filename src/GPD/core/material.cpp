#include "material.h"

#include <cctype>
#include <cerrno>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace gpd {

namespace {

std::string fmt(double v)
{
  std::ostringstream out;
  out << v;
  return out.str();
}

bool is_digit(char c) { return c >= '0' && c <= '9'; }

// [+-] (digits [. [digits]] | . digits) [(e|E) [+-] digits], the whole word
bool decimal_syntax(const std::string &w)
{
  size_t k = 0;
  const size_t n = w.size();
  if (k < n && (w[k] == '+' || w[k] == '-')) ++k;
  size_t mantissa = 0;
  while (k < n && is_digit(w[k])) ++k, ++mantissa;
  if (k < n && w[k] == '.') {
    ++k;
    while (k < n && is_digit(w[k])) ++k, ++mantissa;
  }
  if (mantissa == 0) return false;
  if (k < n && (w[k] == 'e' || w[k] == 'E')) {
    ++k;
    if (k < n && (w[k] == '+' || w[k] == '-')) ++k;
    size_t exponent = 0;
    while (k < n && is_digit(w[k])) ++k, ++exponent;
    if (exponent == 0) return false;
  }
  return k == n;
}

// A positive dimensional value of the file: the range of magnitude_problem
std::string positive(const std::string &who, const std::string &what, double v)
{
  if (!(v > 0.0)) return who + what + " must be > 0 (got " + fmt(v) + ")";
  const std::string p = magnitude_problem(v);
  return p.empty() ? "" : who + what + " " + p;
}

}    // namespace

std::string magnitude_problem(double value)
{
  if (value >= kMinMagnitude && value <= kMaxMagnitude) return "";
  return "must lie between " + fmt(kMinMagnitude) + " and " + fmt(kMaxMagnitude) + " (got " + fmt(value) + ")";
}

std::string parse_decimal(const std::string &word, double &value)
{
  if (word.empty()) return "empty";
  if (!decimal_syntax(word)) return "not a decimal number";
  errno = 0;
  char *end = nullptr;
  value = std::strtod(word.c_str(), &end);
  if (!end || *end != '\0') return "not a decimal number";
  if (!std::isfinite(value)) return "too large for a double";
  // strtod flags underflow with ERANGE; a subnormal result is refused as well
  if ((errno == ERANGE && std::fabs(value) < DBL_MIN) || (value != 0.0 && std::fabs(value) < DBL_MIN))
    return "too small for a double (underflow)";
  return "";
}

std::string validate_material(const Material &m)
{
  const std::string who = "material '" + m.name + "': ";
  std::string p = positive(who, "density", m.density);
  if (p.empty()) p = positive(who, "Young's modulus E", m.youngs);
  if (!p.empty()) return p;
  if (!(m.poisson > 0.0 && m.poisson < 0.5))
    return who + "Poisson's ratio nu must lie in (0, 0.5) (got " + fmt(m.poisson) + ")";
  const ParameterProblem hb = check_hoek_brown(m.hb);
  if (!hb.ok()) {
    const std::string what = hb.field == "sigma_c" ? "compressive strength sigma_c" : "Hoek-Brown " + hb.field;
    return who + what + " " + hb.range + " (got " + fmt(hb.value) + ")";
  }
  p = positive(who, "compressive strength sigma_c", m.hb.sigma_c);
  if (p.empty()) p = positive(who, "Hoek-Brown m_b", m.hb.m_b);
  if (!p.empty()) return p;
  if (m.sigma_t != 0.0) {
    p = positive(who, "tensile strength sigma_t", m.sigma_t);
    if (!p.empty()) return p + "; write '-' for the Hoek-Brown estimate s sigma_c / m_b";
  }
  if (m.fracture_energy != 0.0) {
    p = positive(who, "fracture energy G_f", m.fracture_energy);
    if (!p.empty()) return p + "; leave the column out when G_f is not known";
  }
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
  const char *field[] = {"density", "E", "nu", "sigma_c", "m_b", "s", "a", "sigma_t", "G_f"};
  double *target[] = {&m.density, &m.youngs, &m.poisson, &m.hb.sigma_c, &m.hb.m_b,
                      &m.hb.s,    &m.hb.a,   &m.sigma_t, &m.fracture_energy};
  for (size_t k = 0; k + 1 < words.size(); ++k) {
    if (k == 7 && words[8] == "-") continue;
    const std::string why = parse_decimal(words[k + 1], *target[k]);
    if (!why.empty())
      return "material '" + m.name + "': field " + field[k] + " is not a number" + (k == 7 ? " or '-'" : "") +
          ": '" + words[k + 1] + "' (" + why + "; write it like 2650, 0.25 or 6.9e6)";
  }
  if (words.size() >= 9 && words[8] != "-" && m.sigma_t == 0.0)
    return "material '" + m.name + "': tensile strength sigma_t must be > 0 (got 0); write '-' for the "
           "Hoek-Brown estimate s sigma_c / m_b";
  if (words.size() == 10 && m.fracture_energy == 0.0)
    return "material '" + m.name + "': fracture energy G_f must be > 0 (got 0); leave the column out when "
           "G_f is not known";
  return validate_material(m);
}

std::string split_material_text(const std::string &text, std::vector<std::string> &lines, int &bad_line)
{
  lines.clear();
  bad_line = 0;
  size_t k = 0;
  if (text.compare(0, 3, "\xEF\xBB\xBF") == 0) k = 3;    // UTF-8 byte order mark
  std::string line;
  int lineno = 1;
  auto problem = [&](const std::string &what) {
    bad_line = lineno;
    return what;
  };
  for (; k < text.size(); ++k) {
    const unsigned char c = (unsigned char) text[k];
    if (c == '\n') {
      lines.push_back(line);
      line.clear();
      ++lineno;
    } else if (c == '\r') {
      if (k + 1 < text.size() && text[k + 1] == '\n') continue;    // CR LF
      return problem("a carriage return (CR) ends a line without a line feed: the file has old "
                     "Mac OS line ends; convert it to LF (Unix) or CR LF (Windows) line ends, e.g. "
                     "with tr '\\r' '\\n'");
    } else if (c == 0) {
      return problem("contains a NUL byte: the file is not a text file (or is damaged); write it "
                     "again as plain text");
    } else if (c < 0x20 && c != '\t' && c != '\f' && c != '\v') {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02x", (unsigned) c);
      return problem(std::string("contains the control character ") + hex +
                     ": the file must be plain text; remove it");
    } else if (c == 0x7f) {
      return problem("contains the control character 0x7f (DEL): the file must be plain text; remove it");
    } else {
      line.push_back((char) c);
    }
  }
  if (!line.empty()) lines.push_back(line);
  return "";
}

std::string material_units_tag(const std::string &first_line)
{
  std::istringstream in(first_line);
  std::string w;
  while (in >> w)
    if (w == "UNITS:") return (in >> w) ? w : "";
  return "";
}

std::string parse_material_lines(const std::vector<std::string> &lines, std::vector<Material> &out, int &bad_line)
{
  out.clear();
  bad_line = 0;
  std::vector<int> first_line;
  for (size_t n = 0; n < lines.size(); ++n) {
    const auto words = split_material_line(lines[n]);
    if (words.empty()) continue;
    Material m;
    const std::string msg = parse_material_words(words, m);
    bad_line = (int) n + 1;
    if (!msg.empty()) return msg;
    for (size_t k = 0; k < out.size(); ++k)
      if (out[k].name == m.name)
        return "the file defines '" + m.name + "' twice (lines " + std::to_string(first_line[k]) + " and " +
            std::to_string(n + 1) + "); give each material its own name";
    out.push_back(m);
    first_line.push_back((int) n + 1);
  }
  bad_line = 0;
  return "";
}

}    // namespace gpd
