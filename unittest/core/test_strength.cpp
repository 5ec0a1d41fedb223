// Strength of a type and of a bond (core/strength.h), heterogeneity factors
// (core/heterogeneity.h) and the flaw helpers of bond creation (core/flaw.h).
#include "flaw.h"
#include "heterogeneity.h"
#include "strength.h"

#include <gtest/gtest.h>

#include <cmath>

namespace {

gpd::Material granite()
{
  gpd::Material m;
  m.name = "granite";
  m.density = 2650.0;
  m.youngs = 69e9;
  m.poisson = 0.26;
  m.hb = {200e6, 32.0, 1.0, 0.5};
  m.sigma_t = 6.9e6;
  m.fracture_energy = 30.4;
  return m;
}

}    // namespace

TEST(Strength, MaterialOverridesAndTheCapAtTheTip)
{
  gpd::Strength st;
  // granite's sigma_t 6.9 MPa is above the tip s sigma_c / m_b = 6.25 MPa: capped
  ASSERT_TRUE(gpd::make_strength(granite(), gpd::StrengthOverrides(), gpd::StrengthOptions(), st).ok());
  EXPECT_EQ(st.hb.sigma_c, 200e6);
  EXPECT_TRUE(st.capped);
  EXPECT_EQ(st.sigma_t_given, 6.9e6);
  EXPECT_DOUBLE_EQ(st.sigma_t, 6.25e6);
  EXPECT_EQ(st.fracture_energy, 30.4);
  EXPECT_EQ(st.youngs, 69e9);
  // overrides win; a lower sigma_t is kept
  gpd::StrengthOverrides ov;
  ov.sigma_c = 100e6;
  ov.sigma_t = 2e6;
  ASSERT_TRUE(gpd::make_strength(granite(), ov, gpd::StrengthOptions(), st).ok());
  EXPECT_EQ(st.hb.sigma_c, 100e6);
  EXPECT_EQ(st.hb.m_b, 32.0);
  EXPECT_EQ(st.sigma_t, 2e6);
  EXPECT_FALSE(st.capped);
  // no sigma_t anywhere: the Hoek-Brown estimate
  gpd::Material m = granite();
  m.sigma_t = 0.0;
  ASSERT_TRUE(gpd::make_strength(m, gpd::StrengthOverrides(), gpd::StrengthOptions(), st).ok());
  EXPECT_DOUBLE_EQ(st.sigma_t, 6.25e6);
  // G_f option overrides the material's
  gpd::StrengthOptions opt;
  opt.fracture_energy = 12.0;
  ASSERT_TRUE(gpd::make_strength(granite(), gpd::StrengthOverrides(), opt, st).ok());
  EXPECT_EQ(st.fracture_energy, 12.0);
}

TEST(Strength, ProblemsSayWhatIsWrong)
{
  gpd::Strength st;
  gpd::StrengthOverrides ov;
  ov.m_b = 0.0;
  gpd::StrengthProblem p = gpd::make_strength(granite(), ov, gpd::StrengthOptions(), st);
  EXPECT_EQ(p.subject, "m_b");
  EXPECT_NE(p.predicate.find("must be > 0 (got 0)"), std::string::npos) << p.predicate;
  ov = gpd::StrengthOverrides();
  ov.a = 0.7;
  p = gpd::make_strength(granite(), ov, gpd::StrengthOptions(), st);
  EXPECT_EQ(p.subject, "a");
  EXPECT_NE(p.predicate.find("force_a yes"), std::string::npos) << p.predicate;
  gpd::StrengthOptions any;
  any.any_a = true;
  EXPECT_TRUE(gpd::make_strength(granite(), ov, any, st).ok());
  ov.a = 1.2;
  EXPECT_EQ(gpd::make_strength(granite(), ov, any, st).subject, "a");
  // s = 0: zero tensile and uniaxial compressive strength, refused with the reason (issue 11),
  // whether or not a tensile strength is given
  ov = gpd::StrengthOverrides();
  ov.s = 0.0;
  gpd::Material m = granite();
  m.sigma_t = 0.0;
  p = gpd::make_strength(m, ov, gpd::StrengthOptions(), st);
  EXPECT_EQ(p.subject, "s");
  EXPECT_NE(p.predicate.find("every bond that is not confined breaks at once"), std::string::npos) << p.predicate;
  m.sigma_t = 5e6;
  EXPECT_EQ(gpd::make_strength(m, ov, gpd::StrengthOptions(), st).subject, "s");
  // the magnitude bound of the material file holds for the overrides
  ov = gpd::StrengthOverrides();
  ov.sigma_c = 1e-320;
  p = gpd::make_strength(granite(), ov, gpd::StrengthOptions(), st);
  EXPECT_EQ(p.subject, "sigma_c");
  EXPECT_NE(p.predicate.find("must lie between 1e-100 and 1e+100"), std::string::npos) << p.predicate;
  ov = gpd::StrengthOverrides();
  ov.sigma_t = 1e200;
  EXPECT_EQ(gpd::make_strength(granite(), ov, gpd::StrengthOptions(), st).subject, "sigma_t");
  m = granite();
  m.fracture_energy = 0.0;
  gpd::StrengthOptions soft;
  soft.need_fracture_energy = true;
  p = gpd::make_strength(m, gpd::StrengthOverrides(), soft, st);
  EXPECT_NE(p.subject.find("G_f"), std::string::npos);
  EXPECT_NE(p.predicate.find("granite"), std::string::npos);
}

TEST(Strength, BondBetweenTwoMaterialsTakesTheWeakerOne)
{
  gpd::Strength a, b, c;
  a.hb.sigma_c = 100e6;
  b.hb.sigma_c = 50e6;
  c.hb.sigma_c = 100e6;
  EXPECT_EQ(&gpd::bond_strength(a, 1, b, 2), &b);
  EXPECT_EQ(&gpd::bond_strength(b, 2, a, 1), &b);
  // equal sigma_c: the lower type index, from either end
  EXPECT_EQ(&gpd::bond_strength(a, 1, c, 3), &a);
  EXPECT_EQ(&gpd::bond_strength(c, 3, a, 1), &a);
}

TEST(Heterogeneity, SameFactorFromBothEndsAndUnitWithoutIt)
{
  const gpd::StrengthHeterogeneity none;
  EXPECT_TRUE(none.uniform());
  EXPECT_EQ(none.factor(3, 9), 1.0);
  const gpd::StrengthHeterogeneity wb(6.0, 42);
  EXPECT_FALSE(wb.uniform());
  for (long a = 1; a < 50; ++a) {
    EXPECT_EQ(wb.factor(a, 2 * a + 7), wb.factor(2 * a + 7, a));
    EXPECT_EQ(wb.factor(a, a + 1), gpd::WeibullScale(6.0)(gpd::pair_uniform(42, a, a + 1)));
  }
}

TEST(Flaw, BothEndsOfABondTestTheSameSegment)
{
  const double xi[3] = {0.1, 0.2, 0.0}, xj[3] = {0.13, 0.17, 0.0};
  double X[3] = {xj[0] - xi[0], xj[1] - xi[1], 0.0};
  double mX[3] = {-X[0], -X[1], -0.0};
  double P1[3], Q1[3], P2[3], Q2[3];
  gpd::bond_reference_segment(true, xi, xj, X, P1, Q1);     // seen from i (lower ID)
  gpd::bond_reference_segment(false, xj, xi, mX, P2, Q2);   // seen from j
  for (int d = 0; d < 3; ++d) {
    EXPECT_EQ(P1[d], P2[d]);
    EXPECT_EQ(Q1[d], Q2[d]);
    EXPECT_EQ(P1[d], xi[d]);
  }
  const std::vector<gpd::Flaw> flaws = {gpd::flaw_segment(0.0, 0.0, 0.05, 0.0),
                                        gpd::flaw_segment(0.115, 0.1, 0.115, 0.3)};
  EXPECT_EQ(gpd::first_crossed_flaw(flaws, P1, Q1), 1);
  EXPECT_EQ(gpd::first_crossed_flaw({flaws[0]}, P1, Q1), -1);
  EXPECT_NE(gpd::validate_flaw(gpd::flaw_segment(1, 1, 1, 1)).find("zero length"), std::string::npos);
  const double c[3] = {0, 0, 0}, u[3] = {1, 0, 0}, v[3] = {2, 0, 0};
  EXPECT_NE(gpd::validate_flaw(gpd::flaw_parallelogram(c, u, v)).find("zero area"), std::string::npos);
  const double w[3] = {0, 1, 0};
  EXPECT_EQ(gpd::validate_flaw(gpd::flaw_parallelogram(c, u, w)), "");
}

TEST(Flaw, AParticleOnTheFlawGoesToTheSideOfItsNormal)
{
  // 2D flaw along x from (0, 0) to (1, 0): normal (0, 1); a particle at (0.5, 0) lies on it
  const gpd::Flaw f = gpd::flaw_segment(0.0, 0.0, 1.0, 0.0);
  double N[3];
  gpd::flaw_normal(f, N);
  EXPECT_EQ(N[0], 0.0);
  EXPECT_EQ(N[1], 1.0);
  const double on[3] = {0.5, 1e-12, 0.0}, up[3] = {0.5, 0.7, 0.0}, down[3] = {0.6, -0.7, 0.0};
  const double tol = 1e-9;
  // on the flaw = on the upper side: bonds to the lower side are cut, to the upper are kept
  EXPECT_TRUE(gpd::segment_crosses_flaw(f, on, down, tol));
  EXPECT_TRUE(gpd::segment_crosses_flaw(f, down, on, tol));
  EXPECT_FALSE(gpd::segment_crosses_flaw(f, on, up, tol));
  EXPECT_FALSE(gpd::segment_crosses_flaw(f, up, on, tol));
  // a bond along the flaw between two particles on it is not cut
  const double on2[3] = {0.8, -1e-12, 0.0};
  EXPECT_FALSE(gpd::segment_crosses_flaw(f, on, on2, tol));
  // beyond the end of the flaw nothing is cut; its end points are part of it
  const double far_up[3] = {1.5, 0.5, 0.0}, far_down[3] = {1.5, -0.5, 0.0};
  EXPECT_FALSE(gpd::segment_crosses_flaw(f, far_up, far_down, tol));
  const double end_up[3] = {1.0, 0.5, 0.0}, end_down[3] = {1.0, -0.5, 0.0};
  EXPECT_TRUE(gpd::segment_crosses_flaw(f, end_up, end_down, tol));
  // 3D: the same rule for a plane
  const double c[3] = {0, 0, 0}, u[3] = {1, 0, 0}, v[3] = {0, 1, 0};
  const gpd::Flaw g = gpd::flaw_parallelogram(c, u, v);
  const double p_on[3] = {0.5, 0.5, 0.0}, p_up[3] = {0.5, 0.5, 0.6}, p_down[3] = {0.4, 0.5, -0.6};
  EXPECT_TRUE(gpd::segment_crosses_flaw(g, p_on, p_down, tol));
  EXPECT_FALSE(gpd::segment_crosses_flaw(g, p_on, p_up, tol));
  // position uncertainty grows with the magnitude of the end points
  EXPECT_LT(gpd::flaw_position_uncertainty(f), 1e-14);
  EXPECT_GT(gpd::flaw_position_uncertainty(gpd::flaw_segment(-1e13, 0.0, 1e13, 0.0)), 1e-3);
}
