// Material file parsing and validation; derived constants against hand formulas.
#include "material.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

using gpd::Material;

namespace {

std::vector<std::string> words(const std::string &line) { return gpd::split_material_line(line); }

bool contains(const std::string &s, const std::string &part) { return s.find(part) != std::string::npos; }

Material good()
{
  Material m;
  m.name = "granite";
  m.density = 2650.0;
  m.youngs = 50e9;
  m.poisson = 0.25;
  m.hb.sigma_c = 200e6;
  m.hb.m_b = 25.0;
  m.hb.s = 1.0;
  m.hb.a = 0.5;
  return m;
}

}    // namespace

TEST(Material, SplitDropsComments)
{
  EXPECT_EQ(words("granite 2650 50e9 # comment 1 2 3"), (std::vector<std::string>{"granite", "2650", "50e9"}));
  EXPECT_TRUE(words("# whole line comment").empty());
  EXPECT_TRUE(words("").empty());
  EXPECT_TRUE(words("   \t  ").empty());
  EXPECT_EQ(words("  a\tb   c#d e"), (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_EQ(words("a b c"), (std::vector<std::string>{"a", "b", "c"}));
}

TEST(Material, ParseEightFields)
{
  Material m;
  ASSERT_EQ(gpd::parse_material_words(words("granite 2650 50e9 0.25 200e6 25 1 0.5"), m), "");
  EXPECT_EQ(m.name, "granite");
  EXPECT_EQ(m.density, 2650.0);
  EXPECT_EQ(m.youngs, 50e9);
  EXPECT_EQ(m.poisson, 0.25);
  EXPECT_EQ(m.hb.sigma_c, 200e6);
  EXPECT_EQ(m.hb.m_b, 25.0);
  EXPECT_EQ(m.hb.s, 1.0);
  EXPECT_EQ(m.hb.a, 0.5);
  EXPECT_EQ(m.fracture_energy, 0.0);
  // tensile strength derived: s sigma_c / m_b = 200e6 / 25 = 8 MPa
  EXPECT_DOUBLE_EQ(m.tensile_strength(), 8e6);
}

TEST(Material, ParseNineFields)
{
  Material m;
  ASSERT_EQ(gpd::parse_material_words(words("marble 2700 60e9 0.3 100e6 10 0.5 0.55 -"), m), "");
  EXPECT_DOUBLE_EQ(m.tensile_strength(), 0.5 * 100e6 / 10.0);    // '-' -> s sigma_c / m_b
  ASSERT_EQ(gpd::parse_material_words(words("marble 2700 60e9 0.3 100e6 10 0.5 0.55 7e6"), m), "");
  EXPECT_EQ(m.sigma_t, 7e6);
  EXPECT_DOUBLE_EQ(m.tensile_strength(), 7e6);
  EXPECT_EQ(m.hb.a, 0.55);
}

TEST(Material, ParseTenFields)
{
  Material m;
  ASSERT_EQ(gpd::parse_material_words(words("sandstone 2300 15e9 0.2 60e6 12 1 0.5 - 45 # G_f"), m), "");
  EXPECT_EQ(m.fracture_energy, 45.0);
  EXPECT_DOUBLE_EQ(m.tensile_strength(), 5e6);
  ASSERT_EQ(gpd::parse_material_words(words("sandstone 2300 15e9 0.2 60e6 12 1 0.5 4e6 45"), m), "");
  EXPECT_EQ(m.sigma_t, 4e6);
  EXPECT_EQ(m.fracture_energy, 45.0);
}

TEST(Material, RejectsWrongFieldCount)
{
  Material m;
  const std::string seven = gpd::parse_material_words(words("granite 2650 50e9 0.25 200e6 25 1"), m);
  EXPECT_FALSE(seven.empty());
  EXPECT_TRUE(contains(seven, "7")) << seven;
  const std::string eleven = gpd::parse_material_words(words("granite 2650 50e9 0.25 200e6 25 1 0.5 - 45 9"), m);
  EXPECT_FALSE(eleven.empty());
  EXPECT_TRUE(contains(eleven, "11")) << eleven;
  EXPECT_FALSE(gpd::parse_material_words({}, m).empty());
}

TEST(Material, RejectsNonNumbersNamingTheField)
{
  const std::vector<std::string> base = words("granite 2650 50e9 0.25 200e6 25 1 0.5 - 45");
  const char *names[] = {"density", "E", "nu", "sigma_c", "m_b", "s", "a", "sigma_t", "G_f"};
  for (int k = 1; k <= 9; ++k)
    for (const char *bad : {"abc", "1.5x", "nan", "inf", "--", ""}) {
      if (k == 8 && std::string(bad) == "-") continue;
      std::vector<std::string> w = base;
      w[k] = bad;
      Material m;
      const std::string msg = gpd::parse_material_words(w, m);
      EXPECT_FALSE(msg.empty()) << "field " << names[k - 1] << " = '" << bad << "'";
      EXPECT_TRUE(contains(msg, std::string("field ") + names[k - 1] + " ")) << msg;
    }
}

TEST(Material, ParseRunsValidation)
{
  Material m;
  const std::string msg = gpd::parse_material_words(words("granite 2650 50e9 0.5 200e6 25 1 0.5"), m);
  EXPECT_TRUE(contains(msg, "Poisson")) << msg;
}

TEST(Material, ValidateAcceptsGoodAndBoundaryValues)
{
  EXPECT_EQ(gpd::validate_material(good()), "");
  Material m = good();
  m.hb.s = 1e-6;    // a very poor rock mass: small but positive
  EXPECT_EQ(gpd::validate_material(m), "");
  m.hb.s = 1.0;
  m.hb.a = 0.65;
  EXPECT_EQ(gpd::validate_material(m), "");
  m.hb.a = 0.5;
  m.poisson = 1e-3;
  EXPECT_EQ(gpd::validate_material(m), "");
  m.poisson = 0.499;
  EXPECT_EQ(gpd::validate_material(m), "");
  m = good();
  m.density = gpd::kMinMagnitude;
  m.youngs = gpd::kMaxMagnitude;
  m.sigma_t = 1e6;
  m.fracture_energy = 1e-3;
  EXPECT_EQ(gpd::validate_material(m), "");
}

TEST(Material, ValidateRejectsBadValues)
{
  struct Bad {
    void (*set)(Material &);
    const char *expect;
  };
  const Bad bad[] = {
      {[](Material &m) { m.poisson = 0.5; }, "Poisson"},
      {[](Material &m) { m.poisson = 0.6; }, "Poisson"},
      {[](Material &m) { m.poisson = -1.0; }, "Poisson"},
      {[](Material &m) { m.youngs = 0.0; }, "Young"},
      {[](Material &m) { m.youngs = -1e9; }, "Young"},
      {[](Material &m) { m.hb.sigma_c = 0.0; }, "sigma_c"},
      {[](Material &m) { m.hb.sigma_c = -5.0; }, "sigma_c"},
      {[](Material &m) { m.hb.m_b = 0.0; }, "m_b"},
      {[](Material &m) { m.hb.m_b = -2.0; }, "m_b"},
      {[](Material &m) { m.hb.s = -0.01; }, "s must"},
      {[](Material &m) { m.hb.s = 1.01; }, "s must"},
      {[](Material &m) { m.hb.a = 0.49; }, "a must"},
      {[](Material &m) { m.hb.a = 0.66; }, "a must"},
      {[](Material &m) { m.density = 0.0; }, "density"},
      {[](Material &m) { m.density = -1.0; }, "density"},
      {[](Material &m) { m.sigma_t = -1.0; }, "sigma_t"},
      {[](Material &m) { m.fracture_energy = -1.0; }, "G_f"},
      // issue 11: values that were taken although outside the documented ranges
      {[](Material &m) { m.poisson = 0.0; }, "nu must lie in (0, 0.5)"},
      {[](Material &m) { m.poisson = -0.9; }, "nu must lie in (0, 0.5)"},
      {[](Material &m) { m.hb.s = 0.0; }, "s = 0 means zero tensile"},
      {[](Material &m) { m.youngs = 1e-320; }, "E must lie between 1e-100 and 1e+100"},
      {[](Material &m) { m.youngs = 1e300; }, "E must lie between"},
      {[](Material &m) { m.density = 1e-200; }, "density must lie between"},
      {[](Material &m) { m.hb.sigma_c = 1e101; }, "sigma_c must lie between"},
      {[](Material &m) { m.hb.m_b = 1e-101; }, "m_b must lie between"},
      {[](Material &m) { m.sigma_t = 1e-150; }, "sigma_t must lie between"},
      {[](Material &m) { m.fracture_energy = 1e120; }, "G_f must lie between"},
      {[](Material &m) { m.youngs = std::nan(""); }, "Young"},
  };
  for (const Bad &b : bad) {
    Material m = good();
    b.set(m);
    const std::string msg = gpd::validate_material(m);
    EXPECT_FALSE(msg.empty()) << b.expect;
    EXPECT_TRUE(contains(msg, b.expect)) << msg;
    EXPECT_TRUE(contains(msg, "granite")) << msg;
  }
}

TEST(Material, DerivedConstantsMatchHandFormulas)
{
  // E = 50 GPa, nu = 0.25: mu = 50/2.5 = 20 GPa, lambda = 50*0.25/(1.25*0.5) = 20 GPa
  Material m = good();
  EXPECT_NEAR(m.shear_modulus(), 20e9, 1e-6);
  EXPECT_NEAR(m.lame_lambda(), 20e9, 1e-6);
  // E = 10, nu = 0.3: mu = 10/2.6, lambda = 3/(1.3*0.4)
  m.youngs = 10.0;
  m.poisson = 0.3;
  EXPECT_NEAR(m.shear_modulus(), 10.0 / 2.6, 1e-14);
  EXPECT_NEAR(m.lame_lambda(), 3.0 / 0.52, 1e-14);
  // inverse relations E = mu (3 lambda + 2 mu) / (lambda + mu), nu = lambda / (2 (lambda + mu))
  for (double nu : {-0.4, 0.0, 0.1, 0.33, 0.49}) {
    m.youngs = 7.5e10;
    m.poisson = nu;
    const double l = m.lame_lambda(), mu = m.shear_modulus();
    EXPECT_NEAR(mu * (3.0 * l + 2.0 * mu) / (l + mu), m.youngs, 1e-12 * m.youngs);
    EXPECT_NEAR(l / (2.0 * (l + mu)), nu, 1e-12);
  }
  // tensile strength
  m = good();
  m.hb.s = 0.2;
  m.hb.sigma_c = 150e6;
  m.hb.m_b = 12.0;
  EXPECT_DOUBLE_EQ(m.tensile_strength(), 0.2 * 150e6 / 12.0);
  m.sigma_t = 3e6;
  EXPECT_DOUBLE_EQ(m.tensile_strength(), 3e6);
}

// ---- numbers: decimal notation only, finite, no underflow (issue 11) -------------------

TEST(Material, ParseDecimalAcceptsPlainNumbers)
{
  double v = 0.0;
  for (const char *w : {"2650", "0.25", "-3", "+4.5", "6.9e6", "6.9E+06", ".5", "5.", "1e-300", "0"}) {
    EXPECT_EQ(gpd::parse_decimal(w, v), "") << w;
    EXPECT_EQ(v, std::strtod(w, nullptr)) << w;
  }
}

TEST(Material, ParseDecimalRefusesHexInfNanAndJunk)
{
  double v = 0.0;
  for (const char *w : {"0x1p3", "0X10", "inf", "-inf", "infinity", "nan", "NAN(1)", "1e", "e5", ".", "+",
                        "1.2.3", "1e5x", " 1", "1,5", "1e+", "--1"})
    EXPECT_EQ(gpd::parse_decimal(w, v), "not a decimal number") << w;
  EXPECT_EQ(gpd::parse_decimal("", v), "empty");
  EXPECT_EQ(gpd::parse_decimal("1e400", v), "too large for a double");
  EXPECT_NE(gpd::parse_decimal("1e-320", v).find("too small"), std::string::npos);    // subnormal
  EXPECT_NE(gpd::parse_decimal("1e-400", v).find("too small"), std::string::npos);    // underflows to 0
}

TEST(Material, ParseNamesHexFloatsAndRefusesZeroSigmaTAndGf)
{
  Material m;
  std::string msg = gpd::parse_material_words(words("granite 2650 0x1p3 0.25 200e6 25 1 0.5"), m);
  EXPECT_TRUE(contains(msg, "field E is not a number: '0x1p3' (not a decimal number")) << msg;
  msg = gpd::parse_material_words(words("granite 2650 50e9 nan 200e6 25 1 0.5"), m);
  EXPECT_TRUE(contains(msg, "field nu is not a number: 'nan' (not a decimal number")) << msg;
  msg = gpd::parse_material_words(words("granite 2650 50e9 0.25 inf 25 1 0.5"), m);
  EXPECT_TRUE(contains(msg, "field sigma_c")) << msg;
  msg = gpd::parse_material_words(words("granite 2650 1e-320 0.25 200e6 25 1 0.5"), m);
  EXPECT_TRUE(contains(msg, "field E") && contains(msg, "too small")) << msg;
  msg = gpd::parse_material_words(words("granite 2650 50e9 0.25 200e6 25 1 0.5 0"), m);
  EXPECT_TRUE(contains(msg, "sigma_t must be > 0 (got 0); write '-'")) << msg;
  msg = gpd::parse_material_words(words("granite 2650 50e9 0.25 200e6 25 1 0.5 - 0"), m);
  EXPECT_TRUE(contains(msg, "G_f must be > 0 (got 0); leave the column out")) << msg;
  msg = gpd::parse_material_words(words("granite 2650 50e9 0.25 200e6 25 0 0.5"), m);
  EXPECT_TRUE(contains(msg, "Hoek-Brown s must lie in (0, 1]")) << msg;
}

TEST(Material, MagnitudeRange)
{
  EXPECT_EQ(gpd::magnitude_problem(1.0), "");
  EXPECT_EQ(gpd::magnitude_problem(1e-100), "");
  EXPECT_EQ(gpd::magnitude_problem(1e100), "");
  EXPECT_TRUE(contains(gpd::magnitude_problem(1e308), "must lie between 1e-100 and 1e+100 (got 1e+308)"));
  EXPECT_FALSE(gpd::magnitude_problem(0.0).empty());
  EXPECT_FALSE(gpd::magnitude_problem(-1.0).empty());
  EXPECT_FALSE(gpd::magnitude_problem(std::nan("")).empty());
  EXPECT_FALSE(gpd::magnitude_problem(HUGE_VAL).empty());
}

// ---- the bytes of a file: BOM, line ends, NUL and control characters (issue 11) ---------

TEST(Material, SplitTextSkipsBomAndAcceptsCrLf)
{
  std::vector<std::string> lines;
  int bad = -1;
  const std::string text = "\xEF\xBB\xBF# DATE: x UNITS: si\r\n" "granite 2650 50e9 0.25 200e6 25 1 0.5\r\n\r\n";
  ASSERT_EQ(gpd::split_material_text(text, lines, bad), "");
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], "# DATE: x UNITS: si");
  EXPECT_EQ(lines[1], "granite 2650 50e9 0.25 200e6 25 1 0.5");
  EXPECT_EQ(gpd::material_units_tag(lines[0]), "si");
  std::vector<Material> mats;
  ASSERT_EQ(gpd::parse_material_lines(lines, mats, bad), "");
  ASSERT_EQ(mats.size(), 1u);
  EXPECT_EQ(mats[0].name, "granite");
  // the last line needs no line end; tabs and form feeds are white space
  ASSERT_EQ(gpd::split_material_text("a\tb\nc\f", lines, bad), "");
  EXPECT_EQ(lines, (std::vector<std::string>{"a\tb", "c\f"}));
  ASSERT_EQ(gpd::split_material_text("", lines, bad), "");
  EXPECT_TRUE(lines.empty());
}

TEST(Material, SplitTextRefusesCrOnlyNulAndControlCharactersNamingTheLine)
{
  std::vector<std::string> lines;
  int bad = 0;
  std::string msg = gpd::split_material_text("# UNITS: si\rgranite 1 2 3\r", lines, bad);
  EXPECT_TRUE(contains(msg, "carriage return")) << msg;
  EXPECT_EQ(bad, 1);
  msg = gpd::split_material_text(std::string("# UNITS: si\ngran\0ite 2650\n", 26), lines, bad);
  EXPECT_TRUE(contains(msg, "NUL byte")) << msg;
  EXPECT_EQ(bad, 2);
  msg = gpd::split_material_text("# UNITS: si\n\ngranite\x1b 2650\n", lines, bad);
  EXPECT_TRUE(contains(msg, "control character 0x1b")) << msg;
  EXPECT_EQ(bad, 3);
  msg = gpd::split_material_text("\x7f", lines, bad);
  EXPECT_TRUE(contains(msg, "0x7f")) << msg;
}

TEST(Material, UnitsTag)
{
  EXPECT_EQ(gpd::material_units_tag("# DATE: 2026-12-13 UNITS: si CONTRIBUTOR: x"), "si");
  EXPECT_EQ(gpd::material_units_tag("# UNITS: metal"), "metal");
  EXPECT_EQ(gpd::material_units_tag("# UNITS:"), "");
  EXPECT_EQ(gpd::material_units_tag("# no tag"), "");
  EXPECT_EQ(gpd::material_units_tag("\xEF\xBB\xBF# UNITS: si"), "si");    // a BOM is a word of its own here
}

TEST(Material, ParseLinesNamesTheLineAndDuplicates)
{
  std::vector<Material> mats;
  int bad = 0;
  const std::vector<std::string> lines = {"# UNITS: si", "", "granite 2650 50e9 0.25 200e6 25 1 0.5 # ok",
                                          "marble 2700 50e9 0.25 85e6 9 1 0.5", "granite 2650 50e9 0.25 200e6 25 1 0.5"};
  std::string msg = gpd::parse_material_lines(lines, mats, bad);
  EXPECT_TRUE(contains(msg, "defines 'granite' twice (lines 3 and 5)")) << msg;
  EXPECT_EQ(bad, 5);
  const std::vector<std::string> broken = {"# UNITS: si", "granite 2650 50e9 0.6 200e6 25 1 0.5"};
  msg = gpd::parse_material_lines(broken, mats, bad);
  EXPECT_TRUE(contains(msg, "Poisson")) << msg;
  EXPECT_EQ(bad, 2);
}

#ifdef GPD_POTENTIALS_DIR
// Every material line of the shipped file parses and validates (defined by the CMake build).
TEST(Material, ShippedRockFileParses)
{
  std::ifstream in(std::string(GPD_POTENTIALS_DIR) + "/rock.gpd");
  ASSERT_TRUE(in.good()) << GPD_POTENTIALS_DIR "/rock.gpd";
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    const std::vector<std::string> w = gpd::split_material_line(line);
    if (w.empty()) continue;
    Material m;
    EXPECT_EQ(gpd::parse_material_words(w, m), "") << line;
    EXPECT_GT(m.tensile_strength(), 0.0) << line;
    EXPECT_LT(m.tensile_strength(), m.hb.sigma_c) << line;    // rock: sigma_t << sigma_c
    ++n;
  }
  EXPECT_GT(n, 0);
}
#endif
